// The papers' best-of-20 errors, printed beside ours (`trajmicro models --data`): a model
// architecture (a generated model's kModel) on a benchmark split, as its paper's table states it.
#pragma once

#include <string>

namespace trajmicro::tool {

struct PublishedResult {
  const char* model;   // kModel: "sgcn", "multiclass-sgcn"
  const char* split;   // eth, hotel, univ, zara1, zara2, avg (the five ETH/UCY splits' mean), sdd
  double ade, fde;     // best-of-20 minADE / minFDE
  const char* unit;    // m, or px for SDD
  const char* source;  // where the numbers are printed
};

// The published numbers for `model` on `split`, or nullptr when the paper has none.
const PublishedResult* published_result(const std::string& model, const std::string& split);

}  // namespace trajmicro::tool

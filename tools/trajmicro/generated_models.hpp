// The generated models the trajmicro tool can evaluate: each is a trajmicro-codegen forward pass
// built into the tool (tools/trajmicro/CMakeLists.txt) at the host harness's capacity,
// kHostMaxAgents = 128, which covers every test window of ETH/UCY (at most 57 agents) and SDD (26).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "trajmicro/host/evaluate.hpp"

namespace trajmicro::tool {

// How a predictor is asked to run: the evaluation protocol, and for a goal-conditioned model's
// published protocol the split's training tracks (its expert set).
struct PredictorRequest {
  std::string protocol = "deployable";  // or "published"
  std::filesystem::path train_dir;
  Sampler sampler = Sampler::kIid;  // kReleased: goal-conditioned models only
};

struct GeneratedModel {
  std::string name;          // the --model value
  std::string split;         // the split whose training data made it ("" if any split may use it)
  std::string model;         // the generated model's kModel (the architecture: "sgcn", "multiclass-sgcn")
  std::string family;        // its kFamily
  float coordinate_divisor;  // model units = data units / this (must match the data's protocol)
  std::string source;        // spec file and weights, for the output
  std::string protocol;      // the generated model's kProtocol
  std::string sampler;       // its kSampler
  bool conditioned = false;  // its kConditioned: a goal-conditioned forward (both protocols differ)
  // Throws std::runtime_error when the request cannot be met (the published expert set unreadable).
  std::function<std::unique_ptr<host::HostPredictor>(const PredictorRequest&)> make;
};

// Every model built into this binary (none when it was built without the code generator).
const std::vector<GeneratedModel>& generated_models();

}  // namespace trajmicro::tool

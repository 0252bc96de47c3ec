// The model spec every family shares (weights/<name>.json, codegen/specs/*.json), host side, and
// the weights it describes.
//
// A spec names its format and version, the model ("sgcn", "multiclass-sgcn", ...: the family
// reads its own "config" object), the coordinate divisor, the input range (the longest observed
// step the model accepts, from its training data), the weights file (relative to the spec's
// folder) with its sha256, and every parameter tensor with its shape. Checkpoints that use other
// tensor names map them with "stored_names" (our name -> stored name) and list the stored tensors
// the forward does not use in "unused_tensors"; any other stored tensor is an error, so nothing is
// silently ignored.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "trajmicro/host/safetensors.hpp"

namespace trajmicro::host {

class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Shape = std::vector<std::int64_t>;
using TensorShapes = std::vector<std::pair<std::string, Shape>>;

struct ModelSpec {
  std::filesystem::path path;  // the spec file
  std::string model;
  nlohmann::json config;            // the family's own switches (an object)
  float coordinate_divisor = 1.0f;  // model units = scene units / divisor
  float max_step = 0.0f;            // input_range.max_step: the longest observed |dx|, |dy| accepted
  std::filesystem::path weights;    // resolved against the spec's folder
  std::string sha256;               // of the weights file, lowercase hex
  // Every parameter with its shape, sorted by name (nlohmann::json keeps an object's keys sorted,
  // so this is not the file's order); the generated code emits the weights in this order.
  TensorShapes tensors;
  std::map<std::string, std::string> stored_names;
  std::vector<std::string> unused_tensors;

  const std::string& stored_name(const std::string& name) const;
  // Reads and validates the shared fields; throws SpecError naming the file and the field.
  static ModelSpec load(const std::filesystem::path& path);

  // Throws SpecError unless `tensors` are exactly `expected`, shape for shape (in any order), and
  // stored_names maps only those.
  void expect_tensors(const TensorShapes& expected) const;
  // config.<key>, which must exist with that type; throws SpecError.
  int config_int(const char* key) const;
  bool config_bool(const char* key) const;
  std::string config_string(const char* key) const;
  [[noreturn]] void fail(const std::string& what) const;  // SpecError "<path>: <what>"
};

// A model's parameters by our names, float32, as stored (row-major).
struct ModelWeights {
  std::map<std::string, std::vector<float>> tensors;

  const std::vector<float>& operator[](const std::string& name) const;
  const float* data(const std::string& name) const { return (*this)[name].data(); }
  float scalar(const std::string& name) const { return (*this)[name].at(0); }
  std::size_t parameter_count() const;
};

// Checks that the file holds every spec tensor (under its stored name) as F32 with the spec's
// shape and that every other stored tensor is listed as unused. Throws SpecError.
ModelWeights load_weights(const ModelSpec& spec, const SafetensorsFile& file);

std::string shape_text(const Shape& shape);  // "[2, 3]"

}  // namespace trajmicro::host

// The SGCN family's model spec (weights/<name>.json, codegen/specs/*.json) and its weights, host
// side: read by the code generator and by the float reference.
//
// A spec names the model ("sgcn" or "multiclass-sgcn"), its switches (class features, mask kind),
// the fixed architecture numbers (checked: anything else is refused, since the kernels and the
// generator implement exactly this architecture), the coordinate divisor, the weights file
// (relative to the spec's folder) with its sha256, and every parameter tensor with its shape.
// Checkpoints that use other tensor names map them with "stored_names" (our name -> stored name)
// and list the stored tensors the forward does not use in "unused_tensors"; any other stored
// tensor is an error, so nothing is silently ignored.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "trajmicro/host/safetensors.hpp"
#include "trajmicro/models/sgcn/features.hpp"

namespace trajmicro::host {

class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MaskKind { kFixed, kAdaptive };

// The architecture the kernels implement (MODELS.md "SGCN and Multiclass-SGCN").
inline constexpr int kSgcnHeads = 4;
inline constexpr int kSgcnWidth = 64;
inline constexpr int kSgcnGcnWidth = 16;
inline constexpr int kSgcnMaskLayers = 7;
inline constexpr int kSgcnTcnLayers = 5;

struct SgcnSpec {
  std::filesystem::path path;       // the spec file
  std::string model;                // "sgcn" or "multiclass-sgcn"
  bool class_features = false;
  MaskKind mask = MaskKind::kFixed;
  float coordinate_divisor = 1.0f;  // model units = scene units / divisor
  std::filesystem::path weights;    // resolved against the spec's folder
  std::string sha256;               // of the weights file, lowercase hex
  // Every parameter with its shape, sorted by name (nlohmann::json keeps an object's keys sorted,
  // so this is not the file's order); the generated code emits the weights in this order.
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> tensors;
  std::map<std::string, std::string> stored_names;
  std::vector<std::string> unused_tensors;

  int input_features() const { return sgcn_input_features(class_features); }  // (t + 1, dx, dy[, one-hot 6])
  const std::string& stored_name(const std::string& name) const;

  // Reads and validates; throws SpecError naming the file and the field.
  static SgcnSpec load(const std::filesystem::path& path);
};

// Parameter names and shapes the forward pass needs (the spec's tensors must be exactly these), in
// the order of MODELS.md's layers.
std::vector<std::pair<std::string, std::vector<std::int64_t>>> sgcn_parameters(bool class_features);

// The model's parameters by our names, float32, checked against the spec and the architecture.
struct SgcnWeights {
  bool class_features = false;
  MaskKind mask = MaskKind::kFixed;
  std::map<std::string, std::vector<float>> tensors;

  const std::vector<float>& operator[](const std::string& name) const;
  const float* data(const std::string& name) const { return (*this)[name].data(); }
  float scalar(const std::string& name) const { return (*this)[name].at(0); }
  std::size_t parameter_count() const;
};

// Checks that the file holds every spec tensor (under its stored name) as F32 with the spec's
// shape, that the spec's tensors are exactly sgcn_parameters(), and that every other stored tensor
// is listed as unused. Throws SpecError.
SgcnWeights load_sgcn_weights(const SgcnSpec& spec, const SafetensorsFile& file);

}  // namespace trajmicro::host

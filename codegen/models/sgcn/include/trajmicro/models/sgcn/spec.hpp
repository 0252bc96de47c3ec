// The SGCN family's model spec and weights, host side: the shared spec (model_spec.hpp) plus the
// family's config — its two switches (class features, mask kind) and the fixed architecture numbers,
// checked: anything else is refused, since the kernels and the generator implement exactly this
// architecture. Read by the code generator and by the float reference.
#pragma once

#include <string>
#include <vector>

#include "trajmicro/host/model_spec.hpp"
#include "trajmicro/models/sgcn/features.hpp"

namespace trajmicro::host {

enum class MaskKind { kFixed, kAdaptive };

// The architecture the kernels implement (docs/models.md "SGCN and Multiclass-SGCN").
inline constexpr int kSgcnHeads = 4;
inline constexpr int kSgcnWidth = 64;
inline constexpr int kSgcnGcnWidth = 16;
inline constexpr int kSgcnMaskLayers = 7;
inline constexpr int kSgcnTcnLayers = 5;

struct SgcnSpec : ModelSpec {
  bool class_features = false;
  MaskKind mask = MaskKind::kFixed;

  int input_features() const { return sgcn_input_features(class_features); }  // (t + 1, dx, dy[, one-hot 6])

  // Reads and validates ("model" is sgcn or multiclass-sgcn, the tensors are sgcn_parameters());
  // throws SpecError naming the file and the field.
  static SgcnSpec load(const std::filesystem::path& path);
};

// Parameter names and shapes the forward pass needs (the spec's tensors must be exactly these), in
// the order of docs/models.md's steps.
TensorShapes sgcn_parameters(bool class_features);

// The model's parameters by our names, with the switches the float reference needs.
struct SgcnWeights : ModelWeights {
  bool class_features = false;
  MaskKind mask = MaskKind::kFixed;
};

// load_weights() of the spec's tensors (model_spec.hpp). Throws SpecError.
SgcnWeights load_sgcn_weights(const SgcnSpec& spec, const SafetensorsFile& file);

}  // namespace trajmicro::host

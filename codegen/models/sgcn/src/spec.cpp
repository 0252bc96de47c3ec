#include "trajmicro/models/sgcn/spec.hpp"

#include "trajmicro/prediction.hpp"

namespace trajmicro::host {

TensorShapes sgcn_parameters(bool class_features) {
  const std::int64_t w = kSgcnWidth, h = kSgcnHeads, g = kSgcnGcnWidth, t = kObsLen, p = kPredLen;
  const std::int64_t x_features = sgcn_input_features(class_features) - 1;  // (dx, dy[, one-hot])
  TensorShapes out;
  for (const char* branch : {"spatial_attn", "temporal_attn"}) {
    const std::string b = branch;
    out.push_back({b + ".motion_embed.weight", {w, b == "spatial_attn" ? 2 : 3}});
    out.push_back({b + ".motion_embed.bias", {w}});
    if (class_features) {
      out.push_back({b + ".class_embed.weight", {w, kNumAgentClasses}});
      out.push_back({b + ".class_embed.bias", {w}});
    }
    out.push_back({b + ".query.weight", {w, w}});
    out.push_back({b + ".query.bias", {w}});
    out.push_back({b + ".key.weight", {w, w}});
    out.push_back({b + ".key.bias", {w}});
  }
  out.push_back({"fusion_conv.weight", {t, t, 1, 1}});
  out.push_back({"fusion_conv.bias", {t}});
  out.push_back({"fusion_prelu.weight", {1}});
  for (const char* stack : {"spatial_mask_layers", "temporal_mask_layers"}) {
    for (int l = 0; l < kSgcnMaskLayers; ++l) {
      const std::string b = std::string(stack) + "." + std::to_string(l);
      out.push_back({b + ".conv3x1.weight", {h, h, 3, 1}});
      out.push_back({b + ".conv1x3.weight", {h, h, 1, 3}});
      out.push_back({b + ".conv1x3.bias", {h}});
      out.push_back({b + ".prelu.weight", {1}});
    }
  }
  for (const char* layer : {"gcn_st_spatial", "gcn_st_temporal", "gcn_ts_temporal", "gcn_ts_spatial"}) {
    const std::string b = layer;
    const bool first = b == "gcn_st_spatial" || b == "gcn_ts_temporal";
    out.push_back({b + ".linear.weight", {g, first ? x_features : g}});
    out.push_back({b + ".prelu.weight", {1}});
  }
  out.push_back({"head_mix.weight", {h, h, 1, 1}});
  for (int l = 0; l < kSgcnTcnLayers; ++l) {
    const std::string b = "tcn." + std::to_string(l);
    out.push_back({b + ".conv.weight", {p, l == 0 ? t : p, 3, 3}});
    out.push_back({b + ".conv.bias", {p}});
    out.push_back({b + ".prelu.weight", {1}});
  }
  out.push_back({"output.weight", {kStepGaussianFloats, g}});
  out.push_back({"output.bias", {kStepGaussianFloats}});
  return out;
}

SgcnSpec SgcnSpec::load(const std::filesystem::path& path) {
  SgcnSpec spec;
  static_cast<ModelSpec&>(spec) = ModelSpec::load(path);
  if (spec.model != "sgcn" && spec.model != "multiclass-sgcn")
    spec.fail("model '" + spec.model + "' is not sgcn or multiclass-sgcn");
  spec.class_features = spec.config_bool("class_features");
  const std::string mask = spec.config_string("mask");
  if (mask != "fixed" && mask != "adaptive") spec.fail("config.mask '" + mask + "' is not fixed or adaptive");
  spec.mask = mask == "fixed" ? MaskKind::kFixed : MaskKind::kAdaptive;
  const std::pair<const char*, int> fixed[] = {{"obs_len", kObsLen},          {"pred_len", kPredLen},
                                               {"heads", kSgcnHeads},         {"width", kSgcnWidth},
                                               {"gcn_width", kSgcnGcnWidth},  {"mask_layers", kSgcnMaskLayers},
                                               {"tcn_layers", kSgcnTcnLayers}};
  for (const auto& [key, value] : fixed) {
    if (spec.config_int(key) != value) {
      spec.fail(std::string("config.") + key + " must be " + std::to_string(value) +
                " (the architecture the kernels implement)");
    }
  }
  spec.expect_tensors(sgcn_parameters(spec.class_features));
  return spec;
}

SgcnWeights load_sgcn_weights(const SgcnSpec& spec, const SafetensorsFile& file) {
  SgcnWeights w;
  static_cast<ModelWeights&>(w) = load_weights(spec, file);
  w.class_features = spec.class_features;
  w.mask = spec.mask;
  return w;
}

}  // namespace trajmicro::host

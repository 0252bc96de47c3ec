#include "trajmicro/models/uniedge/spec.hpp"

#include <algorithm>
#include <cmath>

#include "trajmicro/goals.hpp"

#include "trajmicro/prediction.hpp"

namespace trajmicro::host {

TensorShapes uniedge_parameters() {
  const std::int64_t w = kUniEdgeWidth, f = kUniEdgeFfnWidth;
  TensorShapes out = {
      {"W_pos", {kUniEdgeTokens, w}},
      {"embedding_norm.weight", {32, 1}},
      {"embedding_norm.bias", {32}},
      {"embedding_angle.weight", {32, 1}},
      {"embedding_angle.bias", {32}},
      {"embedding_vel.weight", {64, 2}},
      {"embedding_vel.bias", {64}},
      {"EdgeEmbed.weight", {w, 1}},
      {"EdgeEmbed.bias", {w}},
      {"HodgeGCN.bias", {w}},
      {"HodgeGCN.lins.0.weight", {w, w}},
      {"EdgeCausal.weight", {2, w}},
      {"EdgeCausal.bias", {2}},
      {"NodeGAT.att", {1, 1, w}},
      {"NodeGAT.bias", {w}},
      {"NodeGAT.lin_l.weight", {w, w}},
      {"NodeGAT.lin_l.bias", {w}},
      {"NodeGAT.lin_r.weight", {w, w}},
      {"NodeGAT.lin_r.bias", {w}},
      {"NodeGCN.bias", {w}},
      {"NodeGCN.lin.weight", {w, w}},
  };
  for (int l = 0; l < kUniEdgeLayers; ++l) {
    const std::string b = "encoder.attn_layers." + std::to_string(l) + ".";
    for (const char* p : {"query_projection", "key_projection", "value_projection", "out_projection"}) {
      out.push_back({b + "attention." + p + ".weight", {w, w}});
      out.push_back({b + "attention." + p + ".bias", {w}});
    }
    out.push_back({b + "conv1.weight", {f, w, 1}});
    out.push_back({b + "conv1.bias", {f}});
    out.push_back({b + "conv2.weight", {w, f, 1}});
    out.push_back({b + "conv2.bias", {w}});
    for (const char* norm : {"norm1", "norm2"}) {
      out.push_back({b + norm + ".weight", {w}});
      out.push_back({b + norm + ".bias", {w}});
    }
  }
  out.push_back({"encoder.norm.weight", {w}});
  out.push_back({"encoder.norm.bias", {w}});
  out.push_back({"output.weight", {kStepGaussianFloats, w}});
  out.push_back({"output.bias", {kStepGaussianFloats}});
  return out;
}

UniEdgeSpec UniEdgeSpec::load(const std::filesystem::path& path) {
  UniEdgeSpec spec;
  static_cast<ModelSpec&>(spec) = ModelSpec::load(path);
  if (spec.model != "uniedge") spec.fail("model '" + spec.model + "' is not uniedge");
  const std::pair<const char*, int> fixed[] = {{"obs_len", kObsLen},
                                               {"pred_len", kPredLen},
                                               {"patch_len", kUniEdgePatchLen},
                                               {"patch_stride", kUniEdgePatchStride},
                                               {"width", kUniEdgeWidth},
                                               {"heads", kUniEdgeHeads},
                                               {"ffn_width", kUniEdgeFfnWidth},
                                               {"layers", kUniEdgeLayers},
                                               {"hodge_k", 1}};
  for (const auto& [key, value] : fixed) {
    if (spec.config_int(key) != value) {
      spec.fail(std::string("config.") + key + " must be " + std::to_string(value) +
                " (the architecture the kernels implement)");
    }
  }
  if (spec.config_int("dist_threshold") != 2) spec.fail("config.dist_threshold must be 2 (metres, as released)");
  const nlohmann::json& db = spec.config.contains("goal_database") ? spec.config["goal_database"] : nlohmann::json();
  if (!db.is_object() || !db.contains("experts") || !db["experts"].is_string()) {
    spec.fail("config.goal_database needs a string 'experts' (the training track folder)");
  }
  spec.goal_database.experts = spec.path.parent_path() / db["experts"].get<std::string>();
  const auto count = [&](const char* key, int low, int high) {
    if (!db.contains(key) || !db[key].is_number_integer())
      spec.fail(std::string("config.goal_database.") + key + " must be an integer");
    const auto v = db[key].get<long long>();
    if (v < low || v > high) {
      spec.fail(std::string("config.goal_database.") + key + " must be in [" + std::to_string(low) + ", " +
                std::to_string(high) + "]");
    }
    return static_cast<int>(v);
  };
  spec.goal_database.retrieved = count("retrieved", 1, goals::kMaxRetrieved);
  spec.goal_database.entries = count("entries", spec.goal_database.retrieved, 1 << 20);
  spec.goal_database.hypotheses = count("hypotheses", 1, std::min(goals::kMaxCentres, spec.goal_database.retrieved));
  spec.expect_tensors(uniedge_parameters());
  return spec;
}

FoldedEdgeBranch fold_edge_branch(const ModelWeights& w) {
  const float* embed_w = w.data("EdgeEmbed.weight");  // (128, 1)
  const float* embed_b = w.data("EdgeEmbed.bias");
  const float* hodge_w = w.data("HodgeGCN.lins.0.weight");  // (128, 128)
  const float* hodge_b = w.data("HodgeGCN.bias");
  const float* causal_w = w.data("EdgeCausal.weight");  // (2, 128)
  const float* causal_b = w.data("EdgeCausal.bias");
  FoldedEdgeBranch out;
  for (int c = 0; c < 2; ++c) {
    double slope = 0.0, intercept = causal_b[c];
    for (int k = 0; k < kUniEdgeWidth; ++k) {
      double through_slope = 0.0, through_bias = hodge_b[k];
      for (int j = 0; j < kUniEdgeWidth; ++j) {
        through_slope += static_cast<double>(hodge_w[k * kUniEdgeWidth + j]) * embed_w[j];
        through_bias += static_cast<double>(hodge_w[k * kUniEdgeWidth + j]) * embed_b[j];
      }
      slope += static_cast<double>(causal_w[c * kUniEdgeWidth + k]) * through_slope;
      intercept += static_cast<double>(causal_w[c * kUniEdgeWidth + k]) * through_bias;
    }
    out.slope[c] = static_cast<float>(slope);
    out.intercept[c] = static_cast<float>(intercept);
  }
  return out;
}

UniEdgeWeights load_uniedge_weights(const UniEdgeSpec& spec, const SafetensorsFile& file) {
  UniEdgeWeights w;
  static_cast<ModelWeights&>(w) = load_weights(spec, file);
  w.edge = fold_edge_branch(w);
  return w;
}

}  // namespace trajmicro::host

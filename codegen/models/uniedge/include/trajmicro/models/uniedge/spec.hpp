// UniEdge's model spec and weights, host side: the shared spec (model_spec.hpp) plus the family's
// config, checked against the one architecture the kernels implement (the released ETH
// checkpoint's: patch 3, stride 1, threshold 2 m, width 128, 4 heads, FFN 256, 2 layers, Hodge
// K = 1); anything else is refused. Read by the code generator and by the float reference.
#pragma once

#include <array>
#include <string>

#include "trajmicro/host/model_spec.hpp"
#include "trajmicro/models/uniedge/nodes.hpp"

namespace trajmicro::host {

inline constexpr int kUniEdgePatchLen = 3;
inline constexpr int kUniEdgePatchStride = 1;
inline constexpr int kUniEdgePatches = (kObsLen - kUniEdgePatchLen) / kUniEdgePatchStride + 1;  // 6
inline constexpr int kUniEdgeTokens = kUniEdgePatches + kPredLen;                               // 18
inline constexpr float kUniEdgeDistThreshold = 2.0f;
inline constexpr float kUniEdgeDistEps = 1e-6f;
inline constexpr float kUniEdgeGatSlope = 0.2f;
inline constexpr float kUniEdgeNormEps = 1e-5f;
inline constexpr int kUniEdgeHeads = 4;
inline constexpr int kUniEdgeHeadDim = kUniEdgeWidth / kUniEdgeHeads;  // 32
inline constexpr int kUniEdgeFfnWidth = 256;
inline constexpr int kUniEdgeLayers = 2;
// The attention's 1 / sqrt(32) scale as the divisor attention_scores takes (within one rounding of
// the released multiply).
inline constexpr float kUniEdgeScoreDivisor = 5.65685424949238019520f;

// config.goal_database: the device's goal database, derived at build time from the expert set of
// the split's training files (experts.hpp).
struct GoalDatabaseConfig {
  std::filesystem::path experts;  // the training track files, resolved against the spec's folder
  int entries = 0;                // entries kept (database_experts), >= retrieved
  int retrieved = 0;              // nearest entries clustered per agent, 1 .. goals::kMaxRetrieved
  int hypotheses = 0;             // k-means centres of predict(), 1 .. min(goals::kMaxCentres, retrieved)
};

struct UniEdgeSpec : ModelSpec {
  GoalDatabaseConfig goal_database;
  // Reads and validates ("model" is uniedge, the config is the one architecture, the tensors are
  // uniedge_parameters(), the goal database's sizes in range); throws SpecError naming the file
  // and the field.
  static UniEdgeSpec load(const std::filesystem::path& path);
};

// Parameter names and shapes the forward pass needs (the module's own names), in forward order.
TensorShapes uniedge_parameters();

// The edge branch Lin(1->128) -> Lin_nobias(128->128) + bias -> Lin(128->2) is affine in the edge
// length d: out[c] = d * slope[c] + intercept[c]. Folded in double from the stored floats (the sums
// in index order), then rounded: the generator and the float reference use these four floats.
struct FoldedEdgeBranch {
  std::array<float, 2> slope{}, intercept{};
};

struct UniEdgeWeights : ModelWeights {
  FoldedEdgeBranch edge;
};

// load_weights() of the spec's tensors (model_spec.hpp) and the folded edge branch. Throws SpecError.
UniEdgeWeights load_uniedge_weights(const UniEdgeSpec& spec, const SafetensorsFile& file);
FoldedEdgeBranch fold_edge_branch(const ModelWeights& w);

}  // namespace trajmicro::host

// Float reference of SGCN and Multiclass-SGCN (host only): the forward pass of docs/models.md written
// straight from the scalar reference kernels, with heap buffers and a runtime agent count. It is
// the oracle the generated code must equal bit for bit, and it is checked against the PyTorch
// goldens (tests/golden) stage by stage.
//
// Layouts are PyTorch's (tests/golden/index.json): input V (T, N, F); attention_spatial,
// fused_spatial, mask_*_spatial, adjacency_spatial (T, 4, N, N); the temporal maps (N, 4, T, T);
// gcn_* (N, 4, T, 16); tcn_output (N, 12, 4, 16); head_per_head (N, 12, 4, 5); output (12, N, 5).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "trajmicro/models/sgcn/features.hpp"
#include "trajmicro/models/sgcn/spec.hpp"
#include "trajmicro/scene.hpp"

namespace trajmicro::host {

using SgcnTrace = std::map<std::string, std::vector<float>>;

class SgcnReference {
 public:
  explicit SgcnReference(SgcnWeights weights) : w_(std::move(weights)) {}

  int input_features() const { return sgcn_input_features(w_.class_features); }
  const SgcnWeights& weights() const { return w_; }

  // v: (8, n, input_features()) -> (12, n, 5). With a trace, every named stage is stored in it.
  std::vector<float> forward(const std::vector<float>& v, int n, SgcnTrace* trace = nullptr) const;

  // The stages forward() chains, each on its own inputs, so a test can feed every stage the
  // PyTorch values of its inputs and measure that stage alone. Each writes its named outputs
  // into `out` (the trace names above).
  void attention_stage(const std::vector<float>& v, int n, SgcnTrace& out) const;  // attention_*
  void fusion_stage(const SgcnTrace& in, int n, SgcnTrace& out) const;             // attention_spatial -> fused_spatial
  // fused_spatial, attention_temporal -> mask_logits_*, mask_*
  void mask_stage(const SgcnTrace& in, int n, SgcnTrace& out) const;
  void adjacency_stage(const SgcnTrace& in, int n, SgcnTrace& out) const;  // attention_*, mask_* -> adjacency_*
  // input, adjacency_* -> gcn_spatial_temporal, gcn_temporal_spatial, gcn_fused
  void gcn_stage(const std::vector<float>& v, const SgcnTrace& in, int n, SgcnTrace& out) const;
  void tcn_stage(const SgcnTrace& in, int n, SgcnTrace& out) const;   // gcn_fused -> tcn_output
  void head_stage(const SgcnTrace& in, int n, SgcnTrace& out) const;  // tcn_output -> head_per_head, output

 private:
  SgcnWeights w_;
};

// The model input V (8, n, F) of a scene (core's build_sgcn_input) as a vector.
template <int MaxAgents>
std::vector<float> sgcn_input(const Scene<MaxAgents>& scene, bool class_features) {
  std::vector<float> v(static_cast<std::size_t>(kObsLen * scene.live_agents() * sgcn_input_features(class_features)));
  build_sgcn_input(scene, class_features, v.data());
  return v;
}

}  // namespace trajmicro::host

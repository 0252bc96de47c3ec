// UniEdge's float reference: the forward pass step by step as docs/models.md numbers it, from the
// reference kernels (kernels/reference.hpp) and the family's node builder (nodes.hpp) only, with
// the arguments the generated code passes them. It is the oracle the generated code must equal bit
// for bit, and it is checked against the PyTorch goldens within their tolerance.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "trajmicro/models/uniedge/spec.hpp"

namespace trajmicro::host {

// One scene's inputs: observed positions (agents x kObsLen points, x then y), the goal displacement
// per agent (x, y) and the placeholder draw (agents x 128).
struct UniEdgeInput {
  int agents = 0;
  std::vector<float> xy, goals, placeholder;
};

// Every named intermediate: "motion" (n, 8, 4); per patch p, "patch<p>.rows" (3n + 1),
// "patch<p>.neighbours" (E), "patch<p>.gat" (3n, 128), "patch<p>.fused" (3n, 128: after the
// whole-graph norm and the residual); "tokens" (n, 18, 128: with W_pos); "encoded" (n, 18, 128:
// after the final norm); "output" (12, n, 5).
using UniEdgeTrace = std::map<std::string, std::vector<float>>;

// One patch's graph and GATv2 output.
struct UniEdgePatchGraph {
  std::vector<float> rows, neighbours, gat;
};

class UniEdgeReference {
 public:
  explicit UniEdgeReference(UniEdgeWeights weights) : w_(std::move(weights)) {}

  // The head (12, n, 5). Inputs must be finite (validated scenes).
  std::vector<float> forward(const UniEdgeInput& input, UniEdgeTrace* trace = nullptr) const;

  // The stages forward() chains, each callable on the golden values of its inputs:
  // 1. goal-relative motion (n, 8, 4);
  std::vector<float> motion_stage(const UniEdgeInput& input) const;
  // 2-5. patch p's nodes, edges and GATv2;
  UniEdgePatchGraph graph_stage(const UniEdgeInput& input, const std::vector<float>& motion, int patch) const;
  // 6-7. its fusion GCN, whole-graph norm and residual (3n, 128);
  std::vector<float> fusion_stage(const UniEdgeInput& input, const std::vector<float>& motion, int patch,
                                  const UniEdgePatchGraph& graph) const;
  // 7-8. the tokens (n, 18, 128) from the six fused patches;
  std::vector<float> token_stage(const UniEdgeInput& input, const std::vector<std::vector<float>>& fused) const;
  // 9. the encoder, agent by agent (n, 18, 128), and the head of the last 12 tokens (12, n, 5).
  std::vector<float> encoder_stage(const std::vector<float>& tokens, int agents) const;
  std::vector<float> head_stage(const std::vector<float>& encoded, int agents) const;

  const UniEdgeWeights& weights() const { return w_; }

 private:
  void patch_nodes(const std::vector<float>& motion, int agents, int patch, float* x) const;
  void encode_agent(float* tokens) const;  // one agent's 18 tokens, in place

  UniEdgeWeights w_;
};

}  // namespace trajmicro::host

// UniEdge's forward pass, step by step as docs/models.md numbers it, from reference kernels only.
#include "trajmicro/models/uniedge/reference.hpp"

#include "trajmicro/kernels/reference.hpp"
#include "trajmicro/prediction.hpp"

namespace trajmicro::host {
namespace {

namespace ref = trajmicro::kernels::ref;
using Buffer = std::vector<float>;

constexpr int kW = kUniEdgeWidth;
constexpr int kL = kUniEdgePatchLen;
constexpr int kTokens = kUniEdgeTokens;

Buffer zeros(std::size_t count) { return Buffer(count, 0.0f); }

}  // namespace

void UniEdgeReference::patch_nodes(const Buffer& motion, int agents, int patch, float* x) const {
  uniedge_patch_nodes(motion.data(), agents, patch * kUniEdgePatchStride, kL, w_.data("embedding_norm.weight"),
                      w_.data("embedding_norm.bias"), w_.data("embedding_angle.weight"),
                      w_.data("embedding_angle.bias"), w_.data("embedding_vel.weight"), w_.data("embedding_vel.bias"),
                      x);
}

Buffer UniEdgeReference::motion_stage(const UniEdgeInput& in) const {
  Buffer motion = zeros(static_cast<std::size_t>(in.agents) * kObsLen * kUniEdgeMotionFloats);
  uniedge_motion(in.xy.data(), in.agents, kObsLen, in.goals.data(), motion.data());
  return motion;
}

// Node buffers are used as the generated code uses them: x -> xl (in place), xr -> h (in place).
UniEdgePatchGraph UniEdgeReference::graph_stage(const UniEdgeInput& in, const Buffer& motion, int patch) const {
  const int n = in.agents, nodes = n * kL;
  UniEdgePatchGraph g;
  g.rows = zeros(static_cast<std::size_t>(nodes) + 1);
  g.neighbours = zeros(static_cast<std::size_t>(nodes) * static_cast<std::size_t>(nodes > 0 ? nodes - 1 : 0));
  ref::patch_graph(in.xy.data(), n, kObsLen, patch * kUniEdgePatchStride, kL, kUniEdgeDistThreshold, kUniEdgeDistEps,
                   g.rows.data(), g.neighbours.data());
  Buffer x = zeros(static_cast<std::size_t>(nodes) * kW), scores = zeros(static_cast<std::size_t>(nodes));
  g.gat = zeros(x.size());
  patch_nodes(motion, n, patch, x.data());
  ref::linear(x.data(), nodes, kW, kW, w_.data("NodeGAT.lin_r.weight"), w_.data("NodeGAT.lin_r.bias"), kW,
              g.gat.data());
  ref::linear_in_place(x.data(), nodes, kW, w_.data("NodeGAT.lin_l.weight"), w_.data("NodeGAT.lin_l.bias"));
  ref::gatv2(x.data(), g.gat.data(), nodes, kW, g.rows.data(), g.neighbours.data(), w_.data("NodeGAT.att"),
             w_.data("NodeGAT.bias"), kUniEdgeGatSlope, scores.data());
  g.neighbours.resize(static_cast<std::size_t>(g.rows[static_cast<std::size_t>(nodes)]));
  return g;
}

// y = Lin(h) in place, agg over the doubled edges, bias + y + ReLU(agg), whole-graph norm, + x.
Buffer UniEdgeReference::fusion_stage(const UniEdgeInput& in, const Buffer& motion, int patch,
                                      const UniEdgePatchGraph& g) const {
  const int n = in.agents, nodes = n * kL;
  Buffer y = g.gat, agg = zeros(y.size());
  ref::linear_in_place(y.data(), nodes, kW, w_.data("NodeGCN.lin.weight"), nullptr);
  ref::edge_scatter(y.data(), kW, in.xy.data(), n, kObsLen, patch * kUniEdgePatchStride, kL, kUniEdgeDistEps,
                    g.rows.data(), g.neighbours.data(), w_.edge.slope.data(), w_.edge.intercept.data(), agg.data());
  ref::fusion_combine(agg.data(), y.data(), w_.data("NodeGCN.bias"), nodes, kW);
  ref::layer_norm_all(agg.data(), nodes, kW, kUniEdgeNormEps);
  patch_nodes(motion, n, patch, y.data());
  ref::add(agg.data(), y.data(), nodes * kW);
  return agg;
}

// The mean over each patch's 3 steps, then [6 patch tokens ; 12 x placeholder] + W_pos.
Buffer UniEdgeReference::token_stage(const UniEdgeInput& in, const std::vector<Buffer>& fused) const {
  const int n = in.agents;
  Buffer tokens = zeros(static_cast<std::size_t>(n) * kTokens * kW);
  const float* pos = w_.data("W_pos");
  for (int i = 0; i < n; ++i) {
    float* agent = tokens.data() + static_cast<std::size_t>(i) * kTokens * kW;
    for (int p = 0; p < kUniEdgePatches; ++p) ref::mean_of(fused[p].data() + i * kL * kW, kL, kW, kW, agent + p * kW);
    for (int s = kUniEdgePatches; s < kTokens; ++s) {
      ref::copy_rows(in.placeholder.data() + i * kW, 1, kW, kW, agent + s * kW, kW);
    }
    ref::add(agent, pos, kTokens * kW);
  }
  return tokens;
}

Buffer UniEdgeReference::encoder_stage(const Buffer& tokens, int agents) const {
  Buffer x = tokens;
  for (int i = 0; i < agents; ++i) encode_agent(x.data() + static_cast<std::size_t>(i) * kTokens * kW);
  return x;
}

Buffer UniEdgeReference::head_stage(const Buffer& encoded, int agents) const {
  Buffer head = zeros(static_cast<std::size_t>(kPredLen) * agents * kStepGaussianFloats);
  Buffer rows = zeros(kPredLen * kStepGaussianFloats);
  for (int i = 0; i < agents; ++i) {
    ref::linear(encoded.data() + (static_cast<std::size_t>(i) * kTokens + kUniEdgePatches) * kW, kPredLen, kW, kW,
                w_.data("output.weight"), w_.data("output.bias"), kStepGaussianFloats, rows.data());
    for (int s = 0; s < kPredLen; ++s) {
      ref::copy_rows(rows.data() + s * kStepGaussianFloats, 1, kStepGaussianFloats, kStepGaussianFloats,
                     head.data() + (static_cast<std::size_t>(s) * agents + i) * kStepGaussianFloats,
                     kStepGaussianFloats);
    }
  }
  return head;
}

// 9. Two post-norm layers over one agent's 18 tokens, then the final norm.
void UniEdgeReference::encode_agent(float* x) const {
  Buffer q = zeros(kTokens * kW), k = zeros(q.size()), v = zeros(q.size()), context = zeros(q.size()),
         mixed = zeros(q.size()), probs = zeros(kUniEdgeHeads * kTokens * kTokens),
         hidden = zeros(kTokens * kUniEdgeFfnWidth);
  for (int l = 0; l < kUniEdgeLayers; ++l) {
    const std::string b = "encoder.attn_layers." + std::to_string(l) + ".";
    const auto proj = [&](const char* name, Buffer& out) {
      const std::string p = b + "attention." + name;
      ref::linear(x, kTokens, kW, kW, w_.data(p + ".weight"), w_.data(p + ".bias"), kW, out.data());
    };
    proj("query_projection", q);
    proj("key_projection", k);
    proj("value_projection", v);
    ref::attention_scores(q.data(), k.data(), kTokens, kUniEdgeHeads, kUniEdgeHeadDim, kUniEdgeScoreDivisor,
                          probs.data());
    ref::attention_context(probs.data(), v.data(), kTokens, kUniEdgeHeads, kUniEdgeHeadDim, context.data());
    ref::linear(context.data(), kTokens, kW, kW, w_.data(b + "attention.out_projection.weight"),
                w_.data(b + "attention.out_projection.bias"), kW, mixed.data());
    ref::add(mixed.data(), x, kTokens * kW);
    ref::layer_norm(mixed.data(), kTokens, kW, w_.data(b + "norm1.weight"), w_.data(b + "norm1.bias"), kUniEdgeNormEps,
                    x);
    ref::linear(x, kTokens, kW, kW, w_.data(b + "conv1.weight"), w_.data(b + "conv1.bias"), kUniEdgeFfnWidth,
                hidden.data());
    ref::gelu_erf(hidden.data(), kTokens * kUniEdgeFfnWidth);
    ref::linear(hidden.data(), kTokens, kUniEdgeFfnWidth, kUniEdgeFfnWidth, w_.data(b + "conv2.weight"),
                w_.data(b + "conv2.bias"), kW, mixed.data());
    ref::add(mixed.data(), x, kTokens * kW);
    ref::layer_norm(mixed.data(), kTokens, kW, w_.data(b + "norm2.weight"), w_.data(b + "norm2.bias"), kUniEdgeNormEps,
                    x);
  }
  ref::layer_norm(x, kTokens, kW, w_.data("encoder.norm.weight"), w_.data("encoder.norm.bias"), kUniEdgeNormEps, x);
}

std::vector<float> UniEdgeReference::forward(const UniEdgeInput& in, UniEdgeTrace* trace) const {
  UniEdgeTrace local;
  UniEdgeTrace& t = trace != nullptr ? *trace : local;
  const Buffer motion = motion_stage(in);
  t["motion"] = motion;
  std::vector<Buffer> fused;
  for (int p = 0; p < kUniEdgePatches; ++p) {
    const UniEdgePatchGraph g = graph_stage(in, motion, p);
    fused.push_back(fusion_stage(in, motion, p, g));
    const std::string name = "patch" + std::to_string(p);
    t[name + ".rows"] = g.rows;
    t[name + ".neighbours"] = g.neighbours;
    t[name + ".gat"] = g.gat;
    t[name + ".fused"] = fused.back();
  }
  t["tokens"] = token_stage(in, fused);
  t["encoded"] = encoder_stage(t["tokens"], in.agents);
  t["output"] = head_stage(t["encoded"], in.agents);
  return t["output"];
}

}  // namespace trajmicro::host

// The UniEdge family for trajmicro-codegen: docs/models.md "UniEdge" as a typed op list over arena
// tensors. Every call passes the kernels the arguments the float reference (reference.cpp) passes
// them, element for element, so the generated forward reproduces its bits. The forward is
// goal-conditioned: it reads the scene and its ForwardConditions (each agent's goal and the key of
// the per-forward placeholder).
//
// Memory: the six patches run one after another through two node buffers (3n x 128: x / xl / agg
// and xr / h / y) and one edge list sized for the worst case (every ordered node pair an edge); what
// a patch leaves is its mean per agent, the n x 6 patch tokens. The transformer then runs agent by
// agent, so only one agent's 18 tokens and their attention buffers are live.
#include "trajmicro/codegen/family.hpp"

#include <algorithm>
#include <cmath>

#include "trajmicro/models/uniedge/experts.hpp"
#include "trajmicro/models/uniedge/spec.hpp"
#include "trajmicro/prediction.hpp"
#include "trajmicro/sampling.hpp"

namespace trajmicro::codegen {
namespace {

constexpr int kW = kUniEdgeWidth;
constexpr int kL = host::kUniEdgePatchLen;
constexpr int kPatches = host::kUniEdgePatches;
constexpr int kTokens = host::kUniEdgeTokens;
constexpr int kFfn = host::kUniEdgeFfnWidth;
constexpr int kHeads = host::kUniEdgeHeads;
constexpr int kHeadDim = host::kUniEdgeHeadDim;

// The folded edge branch (spec.hpp, fold_edge_branch): two derived weight tensors replace the
// three stored layers.
const char* const kEdgeSlope = "folded_edge.slope";
const char* const kEdgeIntercept = "folded_edge.intercept";
const char* const kFoldedTensors[] = {"EdgeEmbed.weight",       "EdgeEmbed.bias",    "HodgeGCN.bias",
                                      "HodgeGCN.lins.0.weight", "EdgeCausal.weight", "EdgeCausal.bias"};

const Size n = Size::symbol("n");
const Size p = Size::symbol("p");
const Size i = Size::symbol("i");
const Size s = Size::symbol("s");
const Size nodes = n * kL;

Stmt linear_call(const std::string& layer, Arg x, const Size& rows, int in, int out, Arg y) {
  return call("linear", {std::move(x), size(rows), size(in), size(in), weight(layer + ".weight"),
                         weight(layer + ".bias"), size(out), std::move(y)});
}

Stmt patch_nodes(const Arg& x) {
  return call("uniedge.patch_nodes",
              {tensor("motion"), size(n), size(p), size(kL), weight("embedding_norm.weight"),
               weight("embedding_norm.bias"), weight("embedding_angle.weight"), weight("embedding_angle.bias"),
               weight("embedding_vel.weight"), weight("embedding_vel.bias"), x});
}

Op input_op(const KernelTable& k) {
  return make_op(k, "docs/models.md steps 1-2: the observed points and goals, goal-relative motion (n, 8, 4)",
                 {call("uniedge.inputs", {scene(), conditions(), tensor("xy"), tensor("goals")}),
                  call("uniedge.motion", {tensor("xy"), size(n), size(kObsLen), tensor("goals"), tensor("motion")})});
}

// Patch p: node_a holds x, then xl, then agg and the fused nodes; node_b holds xr, then h, then y,
// then x again for the residual.
Op patch_op(const KernelTable& k) {
  const Arg a = tensor("node_a"), b = tensor("node_b");
  std::vector<Stmt> patch = {
      call("patch_graph", {tensor("xy"), size(n), size(kObsLen), size(p), size(kL), real(host::kUniEdgeDistThreshold),
                           real(host::kUniEdgeDistEps), tensor("rows"), tensor("neighbours")}),
      patch_nodes(a),
      linear_call("NodeGAT.lin_r", a, nodes, kW, kW, b),
      call("linear_in_place", {a, size(nodes), size(kW), weight("NodeGAT.lin_l.weight"), weight("NodeGAT.lin_l.bias")}),
      call("gatv2", {a, b, size(nodes), size(kW), tensor("rows"), tensor("neighbours"), weight("NodeGAT.att"),
                     weight("NodeGAT.bias"), real(host::kUniEdgeGatSlope), tensor("scores")}),
      call("linear_in_place", {b, size(nodes), size(kW), weight("NodeGCN.lin.weight"), null()}),
      call("edge_scatter",
           {b, size(kW), tensor("xy"), size(n), size(kObsLen), size(p), size(kL), real(host::kUniEdgeDistEps),
            tensor("rows"), tensor("neighbours"), weight(kEdgeSlope), weight(kEdgeIntercept), a}),
      call("fusion_combine", {a, b, weight("NodeGCN.bias"), size(nodes), size(kW)}),
      call("layer_norm_all", {a, size(nodes), size(kW), real(host::kUniEdgeNormEps)}),
      patch_nodes(b),
      call("add", {a, b, size(nodes * kW)}),
      loop("i", n,
           {call("mean_of", {tensor("node_a", i * (kL * kW)), size(kL), size(kW), size(kW),
                             tensor("patch_tokens", (i * kPatches + p) * kW)})}),
  };
  return make_op(k,
                 "docs/models.md steps 3-8 per patch: edges, node features, GATv2, fusion GCN over the doubled "
                 "edges, whole-graph norm, residual; the patch's mean per agent -> patch_tokens (n, 6, 128)",
                 {loop("p", kPatches, std::move(patch))});
}

void encoder_layer(int l, std::vector<Stmt>& out) {
  const std::string b = "encoder.attn_layers." + std::to_string(l) + ".";
  const Arg x = tensor("tokens");
  out.push_back(linear_call(b + "attention.query_projection", x, kTokens, kW, kW, tensor("query")));
  out.push_back(linear_call(b + "attention.key_projection", x, kTokens, kW, kW, tensor("key")));
  out.push_back(linear_call(b + "attention.value_projection", x, kTokens, kW, kW, tensor("value")));
  out.push_back(call("attention_scores", {tensor("query"), tensor("key"), size(kTokens), size(kHeads), size(kHeadDim),
                                          real(host::kUniEdgeScoreDivisor), tensor("probs")}));
  out.push_back(call("attention_context", {tensor("probs"), tensor("value"), size(kTokens), size(kHeads),
                                           size(kHeadDim), tensor("context")}));
  out.push_back(linear_call(b + "attention.out_projection", tensor("context"), kTokens, kW, kW, tensor("mixed")));
  out.push_back(call("add", {tensor("mixed"), x, size(kTokens * kW)}));
  out.push_back(call("layer_norm", {tensor("mixed"), size(kTokens), size(kW), weight(b + "norm1.weight"),
                                    weight(b + "norm1.bias"), real(host::kUniEdgeNormEps), x}));
  out.push_back(linear_call(b + "conv1", x, kTokens, kW, kFfn, tensor("hidden")));
  out.push_back(call("gelu_erf", {tensor("hidden"), size(kTokens * kFfn)}));
  out.push_back(linear_call(b + "conv2", tensor("hidden"), kTokens, kFfn, kW, tensor("mixed")));
  out.push_back(call("add", {tensor("mixed"), x, size(kTokens * kW)}));
  out.push_back(call("layer_norm", {tensor("mixed"), size(kTokens), size(kW), weight(b + "norm2.weight"),
                                    weight(b + "norm2.bias"), real(host::kUniEdgeNormEps), x}));
}

// Per agent: [its 6 patch tokens ; 12 x its placeholder] + W_pos, two encoder layers, the final
// norm (of the 12 future tokens only: the norm is per row, so the other 6 would be discarded), the
// output head.
Op transformer_op(const KernelTable& k) {
  const Arg x = tensor("tokens");
  std::vector<Stmt> agent = {
      call("copy_rows", {tensor("patch_tokens", i * (kPatches * kW)), size(kPatches), size(kW), size(kW), x, size(kW)}),
      call("uniedge.placeholder", {conditions(), size(i), tensor("tokens", kPatches * kW)}),
      loop("s", kPredLen - 1,
           {call("copy_rows", {tensor("tokens", kPatches * kW), size(1), size(kW), size(kW),
                               tensor("tokens", (s + (kPatches + 1)) * kW), size(kW)})}),
      call("add", {x, weight("W_pos"), size(kTokens * kW)}),
  };
  for (int l = 0; l < host::kUniEdgeLayers; ++l) encoder_layer(l, agent);
  const Arg future = tensor("tokens", kPatches * kW);
  agent.push_back(call("layer_norm", {future, size(kPredLen), size(kW), weight("encoder.norm.weight"),
                                      weight("encoder.norm.bias"), real(host::kUniEdgeNormEps), future}));
  agent.push_back(linear_call("output", future, kPredLen, kW, kStepGaussianFloats, tensor("head_rows")));
  agent.push_back(
      loop("s", kPredLen, {call("step_gaussian", {tensor("head_rows", s * kStepGaussianFloats), head_slot(s, i)})}));
  return make_op(k,
                 "docs/models.md steps 8-10 per agent: the 18 tokens (placeholder drawn for this forward), the "
                 "encoder, the final norm and the head",
                 {loop("i", n, std::move(agent))});
}

class UniEdgeSource : public ModelSource {
 public:
  UniEdgeSource(host::UniEdgeSpec spec, host::UniEdgeWeights weights, GoalDatabaseTables goals)
      : spec_(std::move(spec)), weights_(std::move(weights)), goals_(std::move(goals)) {}

  BuiltModel build(int max_agents, bool) const override {
    BuiltModel model;
    model.kernels = shared_kernels();
    add_family_kernels(model.kernels);
    model.includes = {"trajmicro/models/uniedge/nodes.hpp"};
    model.facts.model = spec_.model;
    model.facts.family = "uniedge";
    model.facts.protocol =
        "goal-conditioned: the caller gives each agent's goal (published: from the true future; "
        "deployable: from a goal database)";
    model.facts.sampler =
        "one future per goal hypothesis: per-step i.i.d. bivariate normal of that hypothesis' head, Philox4x32-10 "
        "keyed by (seed, window, agent, step, hypothesis)";
    model.facts.description = "patch graph, GATv2, folded edge branch, per-agent transformer";
    model.facts.conditioned = true;
    model.facts.head_bound = head_bound();
    model.facts.coordinate_divisor = spec_.coordinate_divisor;
    model.facts.max_step = spec_.max_step;
    model.weights = weights();
    model.graph = graph(max_agents, model.kernels);
    model.goal_database = goals_;
    return model;
  }

 private:
  static void add_family_kernels(KernelTable& k) {
    k.add("uniedge.inputs",
          {"::trajmicro::uniedge_inputs",
           {{"scene", Param::kScene}, {"conditions", Param::kConditions}, {"xy", Param::kOut}, {"goals", Param::kOut}},
           [](const CallArgs&) { return Size(0); }});
    k.add("uniedge.motion", {"::trajmicro::uniedge_motion",
                             {{"xy", Param::kIn},
                              {"agents", Param::kSize},
                              {"point_stride", Param::kSize},
                              {"goals", Param::kIn},
                              {"motion", Param::kOut}},
                             [](const CallArgs& a) { return uniedge_motion_flops(a.size("agents")); }});
    k.add("uniedge.patch_nodes",
          {"::trajmicro::uniedge_patch_nodes",
           {{"motion", Param::kIn},
            {"agents", Param::kSize},
            {"first_step", Param::kSize},
            {"patch_len", Param::kSize},
            {"w_speed", Param::kIn},
            {"b_speed", Param::kIn},
            {"w_angle", Param::kIn},
            {"b_angle", Param::kIn},
            {"w_vel", Param::kIn},
            {"b_vel", Param::kIn},
            {"x", Param::kOut}},
           [](const CallArgs& a) { return uniedge_patch_nodes_flops(a.size("agents"), a.size("patch_len")); }});
    // Random draws, not arithmetic of the network: no FLOPs counted.
    k.add("uniedge.placeholder", {"::trajmicro::uniedge_conditioned_placeholder",
                                  {{"conditions", Param::kConditions}, {"agent", Param::kSize}, {"out", Param::kOut}},
                                  [](const CallArgs&) { return Size(0); }});
  }

  // The head is Lin(128 -> 5) of the final LayerNorm's output y = gamma * z + beta, where a
  // normalised row z of width w (biased variance) has sum z = 0 and sum z^2 <= w. So output c is
  // b_c + W_c . beta + a . z with a = W_c * gamma, and over every such z, |a . z| <= sqrt(w) |a - mean(a)|
  // (Cauchy-Schwarz on the zero-sum rows). The largest bound of the five outputs, in double, with a
  // margin of 1e-3 for the float sums: whatever the input, no head entry is larger.
  float head_bound() const {
    const float* w = weights_.data("output.weight");
    const float* b = weights_.data("output.bias");
    const float* gamma = weights_.data("encoder.norm.weight");
    const float* beta = weights_.data("encoder.norm.bias");
    double most = 0.0;
    for (int c = 0; c < kStepGaussianFloats; ++c) {
      double offset = b[c], mean = 0.0;
      for (int k = 0; k < kW; ++k) {
        offset += static_cast<double>(w[c * kW + k]) * beta[k];
        mean += static_cast<double>(w[c * kW + k]) * gamma[k];
      }
      mean /= kW;
      double squares = 0.0;
      for (int k = 0; k < kW; ++k) {
        const double centred = static_cast<double>(w[c * kW + k]) * gamma[k] - mean;
        squares += centred * centred;
      }
      most = std::max(most, std::fabs(offset) + std::sqrt(static_cast<double>(kW) * squares));
    }
    return static_cast<float>(most * 1.001);
  }

  // The stored tensors the forward reads (the folded ones replaced by their two derived tensors),
  // the 1x1 convolutions of the FFN as the (out, in) matrices they are.
  std::vector<WeightTensor> weights() const {
    std::vector<WeightTensor> out;
    for (const auto& [name, shape] : spec_.tensors) {
      bool folded = false;
      for (const char* f : kFoldedTensors) folded = folded || name == f;
      if (folded) continue;
      std::vector<std::int64_t> kept = shape;
      if (kept.size() == 3 && kept[2] == 1) kept.pop_back();
      out.push_back({name, kept, weights_[name]});
    }
    const host::FoldedEdgeBranch& e = weights_.edge;
    out.push_back({kEdgeSlope, {2}, {e.slope[0], e.slope[1]}});
    out.push_back({kEdgeIntercept, {2}, {e.intercept[0], e.intercept[1]}});
    return out;
  }

  Graph graph(int max_agents, const KernelTable& kernels) const {
    const std::size_t m = static_cast<std::size_t>(max_agents), node_count = m * kL;
    Graph g;
    g.tensors = {
        {"xy", m * kObsLen * 2, "(n, 8, 2)"},
        {"goals", m * 2, "(n, 2)"},
        {"motion", m * kObsLen * kUniEdgeMotionFloats, "(n, 8, 4)"},
        {"rows", node_count + 1, "(3n + 1): compressed rows"},
        {"neighbours", node_count * (node_count - 1), "(3n (3n - 1)): every ordered node pair"},
        {"scores", node_count, "(3n): one node's neighbour scores"},
        {"node_a", node_count * kW, "(3n, 128)"},
        {"node_b", node_count * kW, "(3n, 128)"},
        {"patch_tokens", m * kPatches * kW, "(n, 6, 128)"},
        {"tokens", kTokens * kW, "(18, 128): one agent"},
        {"query", kTokens * kW, "(18, 128)"},
        {"key", kTokens * kW, "(18, 128)"},
        {"value", kTokens * kW, "(18, 128)"},
        {"probs", kHeads * kTokens * kTokens, "(4, 18, 18)"},
        {"context", kTokens * kW, "(18, 128)"},
        {"mixed", kTokens * kW, "(18, 128)"},
        {"hidden", kTokens * kFfn, "(18, 256)"},
        {"head_rows", kPredLen * kStepGaussianFloats, "(12, 5)"},
    };
    g.ops = {input_op(kernels), patch_op(kernels), transformer_op(kernels)};
    return g;
  }

  host::UniEdgeSpec spec_;
  host::UniEdgeWeights weights_;
  GoalDatabaseTables goals_;
};

// The deployable goal database of the spec's config.goal_database: evenly spaced entries of the
// expert set (experts.hpp), their 8-step features, self terms and final steps.
GoalDatabaseTables goal_database(const host::UniEdgeSpec& spec) {
  const host::GoalDatabaseConfig& c = spec.goal_database;
  std::vector<host::ExpertTrack> experts;
  try {
    experts = host::read_expert_set(c.experts);
  } catch (const std::exception& e) {
    throw CodegenError(std::string("the goal database's expert set: ") + e.what());
  }
  const auto kept = host::database_experts(experts.size(), static_cast<std::size_t>(c.entries));
  if (kept.size() < static_cast<std::size_t>(c.retrieved)) {
    throw CodegenError("the expert set has " + std::to_string(experts.size()) + " trajectories, fewer than the " +
                       std::to_string(c.retrieved) + " retrieved");
  }
  const host::GoalTables t = host::goal_tables(experts, kept, host::GoalProtocol::kDeployable);
  GoalDatabaseTables out;
  for (const Point& f : t.features) out.features.insert(out.features.end(), {f.x, f.y});
  out.self_terms = t.self_terms;
  for (const Point& f : t.finals) out.finals.insert(out.finals.end(), {f.x, f.y});
  out.retrieved = c.retrieved;
  out.hypotheses = c.hypotheses;
  out.source = std::to_string(t.entries()) + " of the " + std::to_string(experts.size()) +
               " expert trajectories (evenly spaced) of " + c.experts.filename().string() + "/ of " +
               c.experts.parent_path().filename().string() + ", 8-step features";
  return out;
}

std::unique_ptr<ModelSource> load_uniedge(const std::filesystem::path& spec_path,
                                          const std::filesystem::path& weights_path) {
  host::UniEdgeSpec spec = host::UniEdgeSpec::load(spec_path);
  host::UniEdgeWeights weights = host::load_uniedge_weights(spec, host::SafetensorsFile::load(weights_path));
  GoalDatabaseTables goals = goal_database(spec);
  return std::make_unique<UniEdgeSource>(std::move(spec), std::move(weights), std::move(goals));
}

}  // namespace

const Family& uniedge_family() {
  static const Family family{"uniedge", {"uniedge"}, load_uniedge};
  return family;
}

}  // namespace trajmicro::codegen

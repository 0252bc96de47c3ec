// The SGCN family (SGCN, Multiclass-SGCN) for trajmicro-codegen: the forward pass of docs/models.md as a
// typed op list over arena tensors. Every call passes the kernels the same arguments, element for
// element, as the float reference (reference.cpp) does, so the generated forward reproduces its
// bits; only the grouping into steps and tiles differs.
#include <algorithm>

#include "trajmicro/models/sgcn/graph.hpp"

#include "trajmicro/models/sgcn/features.hpp"
#include "trajmicro/prediction.hpp"
#include "trajmicro/sampling.hpp"

namespace trajmicro::codegen {
namespace {

constexpr int kHeads = host::kSgcnHeads;
constexpr int kWidth = host::kSgcnWidth;
constexpr int kGcn = host::kSgcnGcnWidth;
constexpr int kT = kObsLen;
constexpr int kP = kPredLen;
constexpr int kHeadDim = kWidth / kHeads;
constexpr float kAttentionScale = 8.0f;  // sqrt of the model width, not of the head width (docs/models.md)

const Size n = Size::symbol("n");
const Size t = Size::symbol("t");
const Size h = Size::symbol("h");
const Size i = Size::symbol("i");
const Size o = Size::symbol("o");
const Size p = Size::symbol("p");

Stmt linear_call(const std::string& layer, Arg x, const Size& rows, int in, const Size& stride, Arg y) {
  return call("linear", {std::move(x), size(rows), size(in), size(stride), weight(layer + ".weight"),
                         weight(layer + ".bias"), size(kWidth), std::move(y)});
}

// e = motion_embed(x[0..motion)) [+ class_embed(x[motion..motion+6))], Q = query(e), K = key(e),
// scores (4, len, len). The class embedding goes through the Q buffer (free until Q is computed).
std::vector<Stmt> attention_calls(const std::string& branch, const std::string& scratch, const Size& x_offset,
                                  const Size& len, const Size& stride, int motion, bool classes, const Arg& out) {
  const std::string e = scratch + "_e", q = scratch + "_q", k = scratch + "_k";
  std::vector<Stmt> s;
  s.push_back(linear_call(branch + ".motion_embed", tensor("input", x_offset), len, motion, stride, tensor(e)));
  if (classes) {
    s.push_back(linear_call(branch + ".class_embed", tensor("input", x_offset + motion), len, kNumAgentClasses, stride,
                            tensor(q)));
    s.push_back(call("add", {tensor(e), tensor(q), size(len * kWidth)}));
  }
  s.push_back(linear_call(branch + ".query", tensor(e), len, kWidth, kWidth, tensor(q)));
  s.push_back(linear_call(branch + ".key", tensor(e), len, kWidth, kWidth, tensor(k)));
  s.push_back(call("attention_scores",
                   {tensor(q), tensor(k), size(len), size(kHeads), size(kHeadDim), real(kAttentionScale), out}));
  return s;
}

bool same_buffer(const Arg& a, const Arg& b) { return a.name == b.name && a.value == b.value; }

// The seven asymmetric-convolution layers of `stack`, ping-ponging from `first` through a and b;
// returns the buffer that holds the result.
Arg mask_layers(const std::string& stack, const Arg& first, const Arg& a, const Arg& b, const Size& side,
                std::vector<Stmt>& out) {
  Arg in = first;
  for (int l = 0; l < host::kSgcnMaskLayers; ++l) {
    const Arg next = same_buffer(in, a) ? b : a;
    const std::string layer = stack + "." + std::to_string(l);
    out.push_back(call("asymmetric_conv", {in, size(kHeads), size(side), size(side), weight(layer + ".conv3x1.weight"),
                                           weight(layer + ".conv1x3.weight"), weight(layer + ".conv1x3.bias"),
                                           weight_value(layer + ".prelu.weight"), next}));
    in = next;
  }
  return in;
}

Stmt graph_conv(const std::string& layer, const Arg& x, const Size& rows, int in, const Arg& y) {
  return call("linear_prelu", {x, size(rows), size(in), weight(layer + ".linear.weight"), null(), size(kGcn),
                               weight_value(layer + ".prelu.weight"), y});
}

// What every op of one model needs: its kernel table and its switches.
struct Context {
  const KernelTable& kernels;
  bool classes;             // class features (Multiclass-SGCN)
  int f;                    // input features per (step, agent)
  int xf;                   // graph-convolution input: (dx, dy[, one-hot])
  std::string mask_kernel;  // mask_fixed (SGCN) or mask_adaptive (Multiclass-SGCN)
};

const Size map = n * n;               // one head's (n, n) map
const Size tmap = kT * kT;            // one head's (8, 8) map
const Size step_maps = kHeads * map;  // one step's (4, n, n) maps
const Size row = kT * kGcn;           // one (agent, head)'s (8, 16) block of H

Op input_op(const Context& c) {
  return make_op(c.kernels, "docs/models.md input: V = (t + 1, dx, dy[, class one-hot]) per step and agent",
                 {call("sgcn.build_input", {scene(), flag(c.classes), tensor("input")})});
}

Op spatial_attention_op(const Context& c) {
  return make_op(c.kernels,
                 "docs/models.md step 1: spatial attention per step over agents -> spatial_maps (8, 4, n, n)",
                 {loop("t", kT,
                       attention_calls("spatial_attn", "spatial", t * n * c.f + 1, n, c.f, 2, c.classes,
                                       tensor("spatial_maps", t * step_maps)))});
}

Op spatial_mask_op(const Context& c) {
  // Step t's fused maps go into its adjacency slot (free until ZeroSoftmax fills it); the seven
  // mask layers ping-pong between that slot and one tile, an odd count, so the mask ends in the
  // tile and ZeroSoftmax writes the slot.
  static_assert(host::kSgcnMaskLayers % 2 == 1, "the spatial mask must end in the tile");
  const Arg slot = tensor("spatial_adjacency", t * step_maps);
  std::vector<Stmt> step;
  step.push_back(loop("h", kHeads,
                      {call("fusion_channel", {tensor("spatial_maps", h * map), size(kT), size(step_maps), size(map),
                                               weight("fusion_conv.weight"), weight("fusion_conv.bias"),
                                               weight_value("fusion_prelu.weight"), size(t),
                                               tensor("spatial_adjacency", t * step_maps + h * map)})}));
  const Arg mask = mask_layers("spatial_mask_layers", slot, tensor("mask_tile"), slot, n, step);
  step.push_back(call("sigmoid", {mask, size(step_maps)}));
  step.push_back(call(c.mask_kernel, {mask, size(kHeads), size(n), size(n)}));
  step.push_back(call("zero_softmax", {tensor("spatial_maps", t * step_maps), mask, size(kHeads * n), size(n), slot}));
  return make_op(c.kernels,
                 "docs/models.md steps 3-6: spatial fusion, interaction mask and ZeroSoftmax adjacency, one step at "
                 "a time in its adjacency slot and one tile",
                 {loop("t", kT, std::move(step))});
}

Op temporal_attention_op(const Context& c) {
  return make_op(c.kernels,
                 "docs/models.md step 2: temporal attention per agent over steps -> temporal_maps (n, 4, 8, 8)",
                 {loop("i", n,
                       attention_calls("temporal_attn", "temporal", i * c.f, kT, n * c.f, 3, c.classes,
                                       tensor("temporal_maps", i * kHeads * tmap)))});
}

Op temporal_mask_op(const Context& c) {
  const Arg maps = tensor("temporal_maps", i * kHeads * tmap);
  std::vector<Stmt> agent;
  const Arg mask = mask_layers("temporal_mask_layers", maps, tensor("tmask_tile_a"), tensor("tmask_tile_b"), kT, agent);
  agent.push_back(call("sigmoid", {mask, size(kHeads * tmap)}));
  agent.push_back(call(c.mask_kernel, {mask, size(kHeads), size(kT), size(kT)}));
  agent.push_back(call("zero_softmax", {maps, mask, size(kHeads * kT), size(kT), maps}));
  return make_op(c.kernels,
                 "docs/models.md steps 4-6: temporal interaction mask and adjacency per agent; the adjacency "
                 "replaces the maps in place",
                 {loop("i", n, std::move(agent))});
}

Op st_branch_op(const Context& c) {
  // Step 7, the two graph-convolution branches, one head at a time, so only one head's
  // (8 x n x 16) maps are live besides H. The ST pass accumulates H = head_mix(ST) over the input
  // heads in ascending order (conv1x1's own sum order, term by term): each agent's temporal
  // result (8 x 16, step-major like H's rows) goes into H's four output heads straight away, one
  // axpy of 128 each, where copying it back and mixing rows of 16 cost 32 calls per agent and
  // head. The TS pass adds TS head by head.
  return make_op(
      c.kernels,
      "docs/models.md step 7: ST branch per head (spatial, then temporal per agent), H[.][h'] += head_mix[h'][h] ST_h",
      {call("zero", {tensor("hidden"), size(n * kHeads * row)}),
       loop("h", kHeads,
            {loop("t", kT,
                  {call("aggregate", {tensor("spatial_adjacency", (t * kHeads + h) * map), size(n), size(n),
                                      tensor("input", t * n * c.f + 1), size(c.f), size(c.xf), tensor("gcn_agg")}),
                   graph_conv("gcn_st_spatial", tensor("gcn_agg"), n, c.xf, tensor("branch_tile", t * n * kGcn))}),
             loop("i", n,
                  {call("aggregate", {tensor("temporal_maps", (i * kHeads + h) * tmap), size(kT), size(kT),
                                      tensor("branch_tile", i * kGcn), size(n * kGcn), size(kGcn), tensor("gcn_agg")}),
                   graph_conv("gcn_st_temporal", tensor("gcn_agg"), kT, kGcn, tensor("gcn_rows")),
                   loop("o", kHeads,
                        {call("axpy",
                              {tensor("hidden", (i * kHeads + o) * row),
                               weight_value("head_mix.weight", o * kHeads + h), tensor("gcn_rows"), size(row)})})})})});
}

Op ts_branch_op(const Context& c) {
  return make_op(
      c.kernels, "docs/models.md step 7: TS branch per head (temporal, then spatial in place), H[.][h] += TS_h",
      {loop("h", kHeads,
            {loop("i", n,
                  {call("aggregate", {tensor("temporal_maps", (i * kHeads + h) * tmap), size(kT), size(kT),
                                      tensor("input", i * c.f + 1), size(n * c.f), size(c.xf), tensor("gcn_agg")}),
                   graph_conv("gcn_ts_temporal", tensor("gcn_agg"), kT, c.xf, tensor("branch_tile", i * row))}),
             loop("t", kT,
                  {call("aggregate", {tensor("spatial_adjacency", (t * kHeads + h) * map), size(n), size(n),
                                      tensor("branch_tile", t * kGcn), size(row), size(kGcn), tensor("gcn_agg")}),
                   graph_conv("gcn_ts_spatial", tensor("gcn_agg"), n, kGcn, tensor("gcn_rows")),
                   call("copy_rows", {tensor("gcn_rows"), size(n), size(kGcn), size(kGcn),
                                      tensor("branch_tile", t * kGcn), size(row)})}),
             loop("i", n,
                  {call("add",
                        {tensor("hidden", (i * kHeads + h) * row), tensor("branch_tile", i * row), size(row)})})})});
}

Op tcn_head_op(const Context& c) {
  // Steps 8-9 per agent: H viewed as (8 channels, 4 x 16), the TCN, the output head, the mean
  // over the heads.
  std::vector<Stmt> agent;
  agent.push_back(loop("h", kHeads,
                       {call("copy_rows", {tensor("hidden", (i * kHeads + h) * row), size(kT), size(kGcn), size(kGcn),
                                           tensor("tcn_image", h * kGcn), size(kHeads * kGcn)})}));
  agent.push_back(call("conv3x3_prelu", {tensor("tcn_image"), size(kT), size(kHeads), size(kGcn),
                                         weight("tcn.0.conv.weight"), weight("tcn.0.conv.bias"), size(kP),
                                         weight_value("tcn.0.prelu.weight"), flag(false), tensor("tcn_a")}));
  std::string in = "tcn_a";
  for (int l = 1; l < host::kSgcnTcnLayers; ++l) {
    const std::string out = in == "tcn_a" ? "tcn_b" : "tcn_a";
    const std::string layer = "tcn." + std::to_string(l);
    agent.push_back(call("conv3x3_prelu", {tensor(in), size(kP), size(kHeads), size(kGcn),
                                           weight(layer + ".conv.weight"), weight(layer + ".conv.bias"), size(kP),
                                           weight_value(layer + ".prelu.weight"), flag(true), tensor(out)}));
    in = out;
  }
  agent.push_back(call("linear", {tensor(in), size(kP * kHeads), size(kGcn), size(kGcn), weight("output.weight"),
                                  weight("output.bias"), size(kStepGaussianFloats), tensor("head_tile")}));
  agent.push_back(loop("p", kP,
                       {call("mean_of", {tensor("head_tile", p * kHeads * kStepGaussianFloats), size(kHeads),
                                         size(kStepGaussianFloats), size(kStepGaussianFloats), tensor("head_mean")}),
                        call("step_gaussian", {tensor("head_mean"), head_slot(p, i)})}));
  return make_op(
      c.kernels,
      "docs/models.md steps 8-9: TCN on (8 channels, 4 x 16) per agent, output head, mean over heads -> head",
      {loop("i", n, std::move(agent))});
}

class SgcnSource : public ModelSource {
 public:
  SgcnSource(host::SgcnSpec spec, host::SgcnWeights weights) : spec_(std::move(spec)), weights_(std::move(weights)) {}

  BuiltModel build(int max_agents, bool) const override {
    BuiltModel model;
    model.kernels = shared_kernels();
    model.kernels.add("sgcn.build_input",
                      {"::trajmicro::build_sgcn_input",
                       {{"scene", Param::kScene}, {"class_features", Param::kBool}, {"v", Param::kOut}},
                       [](const CallArgs&) { return build_sgcn_input_flops(n); }});
    model.includes = {"trajmicro/models/sgcn/features.hpp"};
    model.facts.model = spec_.model;
    model.facts.family = "sgcn";
    model.facts.protocol = "deployable = published: the forward reads only the observed tracks";
    model.facts.sampler = kSampleFuturesSampler;
    model.facts.description = std::string(spec_.class_features ? "class features" : "no class features") + ", " +
                              (spec_.mask == host::MaskKind::kFixed ? "fixed 0.5 mask" : "adaptive head-mean mask");
    model.facts.class_features = spec_.class_features;
    model.facts.coordinate_divisor = spec_.coordinate_divisor;
    model.facts.max_step = spec_.max_step;
    for (const auto& [name, shape] : spec_.tensors) model.weights.push_back({name, shape, weights_[name]});
    model.graph = graph(max_agents, model.kernels);
    return model;
  }

 private:
  Graph graph(int max_agents, const KernelTable& kernels) const {
    const std::size_t m = static_cast<std::size_t>(max_agents);
    const std::size_t rows = std::max<std::size_t>(m, kT);  // longest row set: agents or steps
    const int f = sgcn_input_features(spec_.class_features);
    const std::string fs = std::to_string(f);
    Graph g;
    g.tensors = {
        {"input", kT * m * static_cast<std::size_t>(f), "(8, n, " + fs + ")"},
        {"spatial_e", m * kWidth, "(n, 64)"},
        {"spatial_q", m * kWidth, "(n, 64)"},
        {"spatial_k", m * kWidth, "(n, 64)"},
        {"temporal_e", kT * kWidth, "(8, 64)"},
        {"temporal_q", kT * kWidth, "(8, 64)"},
        {"temporal_k", kT * kWidth, "(8, 64)"},
        {"spatial_maps", kT * kHeads * m * m, "(8, 4, n, n)"},
        {"mask_tile", kHeads * m * m, "(4, n, n)"},
        {"spatial_adjacency", kT * kHeads * m * m, "(8, 4, n, n)"},
        {"temporal_maps", m * kHeads * kT * kT, "(n, 4, 8, 8)"},
        {"tmask_tile_a", kHeads * kT * kT, "(4, 8, 8)"},
        {"tmask_tile_b", kHeads * kT * kT, "(4, 8, 8)"},
        {"hidden", m * kHeads * kT * kGcn, "(n, 4, 8, 16)"},
        {"branch_tile", kT * m * kGcn, "(8, n, 16) or (n, 8, 16)"},
        {"gcn_agg", rows * kGcn, "(rows, <= 16)"},
        {"gcn_rows", rows * kGcn, "(rows, 16)"},
        {"tcn_image", kT * kHeads * kGcn, "(8, 4, 16)"},
        {"tcn_a", kP * kHeads * kGcn, "(12, 4, 16)"},
        {"tcn_b", kP * kHeads * kGcn, "(12, 4, 16)"},
        {"head_tile", kP * kHeads * kStepGaussianFloats, "(12, 4, 5)"},
        {"head_mean", kStepGaussianFloats, "(5)"},
    };
    const Context c{kernels, spec_.class_features, f, f - 1,
                    spec_.mask == host::MaskKind::kFixed ? "mask_fixed" : "mask_adaptive"};
    // Spatial before temporal attention: the spatial mask pipeline needs only the spatial maps, so
    // the temporal maps are born after the spatial attention's scratch has died.
    g.ops = {input_op(c),         spatial_attention_op(c), spatial_mask_op(c), temporal_attention_op(c),
             temporal_mask_op(c), st_branch_op(c),         ts_branch_op(c),    tcn_head_op(c)};
    return g;
  }

  host::SgcnSpec spec_;
  host::SgcnWeights weights_;
};

std::unique_ptr<ModelSource> load_sgcn(const std::filesystem::path& spec_path,
                                       const std::filesystem::path& weights_path) {
  host::SgcnSpec spec = host::SgcnSpec::load(spec_path);
  host::SgcnWeights weights = host::load_sgcn_weights(spec, host::SafetensorsFile::load(weights_path));
  return sgcn_source(std::move(spec), std::move(weights));
}

}  // namespace

std::unique_ptr<ModelSource> sgcn_source(host::SgcnSpec spec, host::SgcnWeights weights) {
  return std::make_unique<SgcnSource>(std::move(spec), std::move(weights));
}

const Family& sgcn_family() {
  static const Family family{"sgcn", {"sgcn", "multiclass-sgcn"}, load_sgcn};
  return family;
}

}  // namespace trajmicro::codegen

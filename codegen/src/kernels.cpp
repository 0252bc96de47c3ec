#include "trajmicro/codegen/kernels.hpp"

#include <algorithm>

#include "trajmicro/kernels/fast.hpp"
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::codegen {
namespace {

namespace ref = ::trajmicro::kernels::ref;
namespace fast = ::trajmicro::kernels::fast;
using P = Param;

void collect_flops(const KernelTable& kernels, const std::vector<Stmt>& body, const std::vector<std::string>& indices,
                   const Size& trips, Size& total) {
  for (const Stmt& s : body) {
    if (s.is_loop) {
      std::vector<std::string> inner = indices;
      inner.push_back(s.loop.index);
      collect_flops(kernels, s.loop.body, inner, trips * s.loop.extent, total);
      continue;
    }
    const KernelDecl& k = kernels.at(s.call.kernel);
    const Size f = k.flops(CallArgs(k.params, s.call.args));
    for (const auto& index : indices) {
      if (f.uses(index)) throw CodegenError("the FLOPs of a " + s.call.kernel + " call depend on loop index " + index);
    }
    total += trips * f;
  }
}

}  // namespace

CallArgs::CallArgs(const std::vector<std::pair<std::string, Param>>& params, const std::vector<Arg>& args) {
  if (params.size() != args.size()) throw CodegenError("a call has the wrong number of arguments");
  for (std::size_t i = 0; i < params.size(); ++i) by_name_[params[i].first] = &args[i];
}

Size CallArgs::size(const std::string& param) const {
  const auto it = by_name_.find(param);
  if (it == by_name_.end() || it->second->kind != Arg::Kind::kSize)
    throw CodegenError("no size argument '" + param + "'");
  return it->second->value;
}

bool CallArgs::present(const std::string& param) const {
  const auto it = by_name_.find(param);
  if (it == by_name_.end()) throw CodegenError("no argument '" + param + "'");
  return it->second->kind != Arg::Kind::kNull;
}

bool CallArgs::flag(const std::string& param) const {
  const auto it = by_name_.find(param);
  if (it == by_name_.end() || it->second->kind != Arg::Kind::kBool)
    throw CodegenError("no bool argument '" + param + "'");
  return it->second->flag;
}

void KernelTable::add(const std::string& id, KernelDecl decl) {
  if (!decls_.emplace(id, std::move(decl)).second) throw CodegenError("kernel '" + id + "' declared twice");
}

const KernelDecl& KernelTable::at(const std::string& id) const {
  const auto it = decls_.find(id);
  if (it == decls_.end()) throw CodegenError("no kernel '" + id + "' in the kernel table");
  return it->second;
}

KernelTable shared_kernels() {
  KernelTable t;
  t.add("linear", {"k::linear",
                   {{"x", P::kIn},
                    {"rows", P::kSize},
                    {"in", P::kSize},
                    {"x_row_stride", P::kSize},
                    {"w", P::kLinearWeight},
                    {"b", P::kIn},
                    {"out", P::kSize},
                    {"y", P::kOut}},
                   [](const CallArgs& a) {
                     return ref::linear_flops(a.size("rows"), a.size("in"), a.size("out"), a.present("b"));
                   },
                   fast::kLinearScratchBytes});
  t.add("linear_prelu", {"k::linear_prelu",
                         {{"x", P::kIn},
                          {"rows", P::kSize},
                          {"in", P::kSize},
                          {"w", P::kLinearWeight},
                          {"b", P::kIn},
                          {"out", P::kSize},
                          {"slope", P::kFloat},
                          {"y", P::kOut}},
                         [](const CallArgs& a) {
                           return ref::linear_prelu_flops(a.size("rows"), a.size("in"), a.size("out"), a.present("b"));
                         },
                         fast::kLinearScratchBytes});
  t.add("attention_scores", {"k::attention_scores",
                             {{"q", P::kIn},
                              {"k", P::kIn},
                              {"len", P::kSize},
                              {"heads", P::kSize},
                              {"head_dim", P::kSize},
                              {"scale", P::kFloat},
                              {"scores", P::kOut}},
                             [](const CallArgs& a) {
                               return ref::attention_scores_flops(a.size("len"), a.size("heads"), a.size("head_dim"));
                             },
                             fast::kAttentionScoresScratchBytes,
                             false,
                             {{"head_dim", fast::kMaxHeadDim}}});
  t.add("fusion_channel",
        {"k::fusion_channel",
         {{"x", P::kIn},
          {"channels", P::kSize},
          {"x_channel_stride", P::kSize},
          {"plane", P::kSize},
          {"w", P::kIn},
          {"b", P::kIn},
          {"slope", P::kFloat},
          {"c", P::kSize},
          {"y", P::kOut}},
         [](const CallArgs& a) { return ref::fusion_channel_flops(a.size("channels"), a.size("plane")); },
         fast::kConv1x1ScratchBytes});
  t.add("asymmetric_conv", {"k::asymmetric_conv",
                            {{"x", P::kIn},
                             {"channels", P::kSize},
                             {"height", P::kSize},
                             {"width", P::kSize},
                             {"w31", P::kIn},
                             {"w13", P::kIn},
                             {"b13", P::kIn},
                             {"slope", P::kFloat},
                             {"y", P::kOut}},
                            [](const CallArgs& a) {
                              return ref::asymmetric_conv_flops(a.size("channels"), a.size("height"), a.size("width"));
                            },
                            fast::kAsymmetricConvScratchBytes});
  t.add("sigmoid", {"k::sigmoid", {{"v", P::kInOut}, {"count", P::kSize}}, [](const CallArgs& a) {
                      return ref::sigmoid_flops(a.size("count"));
                    }});
  for (const char* kind : {"fixed", "adaptive"}) {
    const std::string id = std::string("mask_") + kind;
    const bool fixed = id == "mask_fixed";
    t.add(id, {"k::" + id,
               {{"m", P::kInOut}, {"heads", P::kSize}, {"rows", P::kSize}, {"cols", P::kSize}},
               [fixed](const CallArgs& a) {
                 return fixed ? ref::mask_fixed_flops(a.size("heads"), a.size("rows"), a.size("cols"))
                              : ref::mask_adaptive_flops(a.size("heads"), a.size("rows"), a.size("cols"));
               }});
  }
  t.add("zero_softmax", {"k::zero_softmax",
                         {{"a", P::kIn}, {"m", P::kIn}, {"rows", P::kSize}, {"len", P::kSize}, {"z", P::kOut}},
                         [](const CallArgs& a) { return ref::zero_softmax_flops(a.size("rows"), a.size("len")); }});
  t.add("aggregate",
        {"k::aggregate",
         {{"z", P::kIn},
          {"rows", P::kSize},
          {"len", P::kSize},
          {"x", P::kIn},
          {"x_row_stride", P::kSize},
          {"features", P::kSize},
          {"y", P::kOut}},
         [](const CallArgs& a) { return ref::aggregate_flops(a.size("rows"), a.size("len"), a.size("features")); }});
  t.add("copy_rows", {"k::copy_rows",
                      {{"x", P::kIn},
                       {"rows", P::kSize},
                       {"cols", P::kSize},
                       {"x_row_stride", P::kSize},
                       {"y", P::kOut},
                       {"y_row_stride", P::kSize}},
                      [](const CallArgs& a) { return ref::copy_rows_flops(a.size("rows"), a.size("cols")); }});
  t.add("add", {"k::add", {{"y", P::kInOut}, {"x", P::kIn}, {"count", P::kSize}}, [](const CallArgs& a) {
                  return ref::add_flops(a.size("count"));
                }});
  t.add("axpy", {"k::axpy",
                 {{"y", P::kInOut}, {"a", P::kFloat}, {"x", P::kIn}, {"count", P::kSize}},
                 [](const CallArgs& a) { return ref::axpy_flops(a.size("count")); }});
  t.add("zero", {"k::zero", {{"y", P::kOut}, {"count", P::kSize}}, [](const CallArgs& a) {
                   return ref::zero_flops(a.size("count"));
                 }});
  t.add("conv3x3_prelu", {"k::conv3x3_prelu",
                          {{"x", P::kIn},
                           {"in_channels", P::kSize},
                           {"height", P::kSize},
                           {"width", P::kSize},
                           {"w", P::kIn},
                           {"b", P::kIn},
                           {"out_channels", P::kSize},
                           {"slope", P::kFloat},
                           {"residual", P::kBool},
                           {"y", P::kOut}},
                          [](const CallArgs& a) {
                            return ref::conv3x3_prelu_flops(a.size("in_channels"), a.size("height"), a.size("width"),
                                                            a.size("out_channels"), a.flag("residual"));
                          },
                          fast::kConv3x3PreluScratchBytes,
                          false,
                          {{"width", fast::kMaxRowLength}}});
  t.add("mean_of", {"k::mean_of",
                    {{"v", P::kIn}, {"count", P::kSize}, {"stride", P::kSize}, {"len", P::kSize}, {"y", P::kOut}},
                    [](const CallArgs& a) { return ref::mean_of_flops(a.size("count"), a.size("len")); }});
  // Graph models (UniEdge): a patch graph's compressed rows, over agent-step nodes. The FLOPs of the
  // kernels that walk its edges are counted at the worst case, every ordered node pair an edge.
  t.add("patch_graph",
        {"k::patch_graph",
         {{"xy", P::kIn},
          {"agents", P::kSize},
          {"point_stride", P::kSize},
          {"first_step", P::kSize},
          {"patch_len", P::kSize},
          {"threshold", P::kFloat},
          {"eps", P::kFloat},
          {"rows", P::kOut},
          {"neighbours", P::kOut}},
         [](const CallArgs& a) { return ref::patch_graph_flops(a.size("agents"), a.size("patch_len")); }});
  t.add("gatv2", {"k::gatv2",
                  {{"xl", P::kIn},
                   {"xr_h", P::kInOut},
                   {"nodes", P::kSize},
                   {"width", P::kSize},
                   {"rows", P::kIn},
                   {"neighbours", P::kIn},
                   {"att", P::kIn},
                   {"bias", P::kIn},
                   {"slope", P::kFloat},
                   {"scores", P::kOut}},
                  [](const CallArgs& a) {
                    const Size nodes = a.size("nodes");
                    return ref::gatv2_flops(nodes, nodes * (nodes - 1), a.size("width"));
                  }});
  t.add("edge_scatter", {"k::edge_scatter",
                         {{"y", P::kIn},
                          {"width", P::kSize},
                          {"xy", P::kIn},
                          {"agents", P::kSize},
                          {"point_stride", P::kSize},
                          {"first_step", P::kSize},
                          {"patch_len", P::kSize},
                          {"eps", P::kFloat},
                          {"rows", P::kIn},
                          {"neighbours", P::kIn},
                          {"slope", P::kIn},
                          {"intercept", P::kIn},
                          {"agg", P::kOut}},
                         [](const CallArgs& a) {
                           const Size nodes = a.size("agents") * a.size("patch_len");
                           return ref::edge_scatter_flops(nodes * (nodes - 1), a.size("width"));
                         }});
  t.add("fusion_combine",
        {"k::fusion_combine",
         {{"z", P::kInOut}, {"y", P::kIn}, {"bias", P::kIn}, {"rows", P::kSize}, {"width", P::kSize}},
         [](const CallArgs& a) { return ref::fusion_combine_flops(a.size("rows"), a.size("width")); }});
  t.add("layer_norm", {"k::layer_norm",
                       {{"x", P::kIn},
                        {"rows", P::kSize},
                        {"width", P::kSize},
                        {"gamma", P::kIn},
                        {"beta", P::kIn},
                        {"eps", P::kFloat},
                        {"y", P::kOut}},
                       [](const CallArgs& a) { return ref::layer_norm_flops(a.size("rows"), a.size("width")); }});
  t.add("layer_norm_all",
        {"k::layer_norm_all",
         {{"x", P::kInOut}, {"rows", P::kSize}, {"width", P::kSize}, {"eps", P::kFloat}},
         [](const CallArgs& a) { return ref::layer_norm_all_flops(a.size("rows"), a.size("width")); }});
  t.add("gelu_erf", {"k::gelu_erf", {{"x", P::kInOut}, {"count", P::kSize}}, [](const CallArgs& a) {
                       return ref::gelu_erf_flops(a.size("count"));
                     }});
  t.add("attention_context", {"k::attention_context",
                              {{"probs", P::kIn},
                               {"v", P::kIn},
                               {"len", P::kSize},
                               {"heads", P::kSize},
                               {"head_dim", P::kSize},
                               {"out", P::kOut}},
                              [](const CallArgs& a) {
                                return ref::attention_context_flops(a.size("len"), a.size("heads"), a.size("head_dim"));
                              }});
  t.add("linear_in_place",
        {"k::linear_in_place",
         {{"x", P::kInOut}, {"rows", P::kSize}, {"width", P::kSize}, {"w", P::kLinearWeight}, {"b", P::kIn}},
         [](const CallArgs& a) { return ref::linear_in_place_flops(a.size("rows"), a.size("width"), a.present("b")); },
         fast::kLinearInPlaceScratchBytes,
         false,
         {{"width", ref::kMaxInPlaceWidth}}});
  KernelDecl store{
      "::trajmicro::step_gaussian", {{"v", P::kIn}, {"slot", P::kHeadSlot}}, [](const CallArgs&) { return Size(0); }};
  store.returns_head_entry = true;
  t.add("step_gaussian", store);
  return t;
}

Size count_flops(const KernelTable& kernels, const std::vector<Stmt>& body) {
  Size total;
  collect_flops(kernels, body, {}, 1, total);
  return total;
}

void check_fast_limits(const KernelTable& kernels, const std::vector<Stmt>& body, int max_agents) {
  for (const Stmt& s : body) {
    if (s.is_loop) {
      check_fast_limits(kernels, s.loop.body, max_agents);
      continue;
    }
    const KernelDecl& k = kernels.at(s.call.kernel);
    const CallArgs args(k.params, s.call.args);
    for (const auto& [param, limit] : k.fast_limits) {
      const double value = args.size(param).at({{"n", static_cast<double>(max_agents)}});
      if (value > limit) {
        throw CodegenError("a " + s.call.kernel + " call has " + param + " " +
                           std::to_string(static_cast<long long>(value)) + " at MaxAgents " +
                           std::to_string(max_agents) + ", above the fast kernel's " + std::to_string(limit));
      }
    }
  }
}

std::size_t max_scratch_bytes(const KernelTable& kernels, const std::vector<Stmt>& body) {
  std::size_t most = 0;
  for (const Stmt& s : body) {
    most =
        std::max(most, s.is_loop ? max_scratch_bytes(kernels, s.loop.body) : kernels.at(s.call.kernel).scratch_bytes);
  }
  return most;
}

}  // namespace trajmicro::codegen

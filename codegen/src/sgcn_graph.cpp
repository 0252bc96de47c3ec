// The SGCN-family op graph. Every block calls kernels through the namespace alias `k` with the same
// arguments, element for element, as the float reference (core/host/src/sgcn_reference.cpp) uses,
// so the generated forward reproduces its bits; only the grouping into steps and tiles differs.
#include <algorithm>
#include <map>

#include "trajmicro/codegen/sgcn.hpp"

namespace trajmicro::codegen {
namespace {

// Replaces ${key} in a template; `complete` demands that no field is left.
std::string fill(std::string text, const std::map<std::string, std::string>& values, bool complete = true) {
  for (const auto& [key, value] : values) {
    const std::string mark = "${" + key + "}";
    for (std::size_t at = text.find(mark); at != std::string::npos; at = text.find(mark, at + value.size())) {
      text.replace(at, mark.size(), value);
    }
  }
  if (complete && text.find("${") != std::string::npos) throw CodegenError("unfilled template field in: " + text);
  return text;
}

// The seven asymmetric-convolution layers, ping-ponging from `first_in` through tiles a and b;
// returns the calls and leaves the result in `*result`.
std::string mask_layers(const std::string& stack, const std::string& first_in, const std::string& tile_a,
                        const std::string& tile_b, const std::string& side, std::string* result) {
  std::string code;
  std::string in = first_in;
  for (int l = 0; l < host::kSgcnMaskLayers; ++l) {
    const std::string out = (in == tile_a) ? tile_b : tile_a;
    const std::string p = stack + "." + std::to_string(l);
    code += fill("    k::asymmetric_conv(${in}, 4, ${side}, ${side}, ${w31}, ${w13}, ${b13}, ${slope}[0], ${out});\n",
                 {{"in", in}, {"out", out}, {"side", side}, {"w31", weight_id(p + ".conv3x1.weight")},
                  {"w13", weight_id(p + ".conv1x3.weight")}, {"b13", weight_id(p + ".conv1x3.bias")},
                  {"slope", weight_id(p + ".prelu.weight")}});
    in = out;
  }
  *result = in;
  return code;
}

}  // namespace

std::string weight_id(const std::string& name) {
  std::string id = "w_" + name;
  std::replace(id.begin(), id.end(), '.', '_');
  return id;
}

std::string packed_weight_id(const std::string& name) { return weight_id(name) + "_io"; }

Graph build_sgcn_graph(const host::SgcnSpec& spec, int max_agents, bool packed_linear_weights) {
  if (max_agents < kMinMaxAgents || max_agents > kMaxMaxAgents) {
    throw CodegenError("MaxAgents " + std::to_string(max_agents) + " outside [" + std::to_string(kMinMaxAgents) + ", " +
                       std::to_string(kMaxMaxAgents) + "]");
  }
  const std::size_t m = static_cast<std::size_t>(max_agents);
  const std::size_t rows = std::max<std::size_t>(m, 8);  // longest row set: agents or steps
  const bool classes = spec.class_features;
  const int f = spec.input_features();
  const int xf = f - 1;
  const std::map<std::string, std::string> common = {
      {"F", std::to_string(f)}, {"XF", std::to_string(xf)}, {"classes", classes ? "true" : "false"}};
  // Fills the op's own fields first: their values may use the common ones (${F}, ...).
  auto code = [&](const std::string& text, const std::map<std::string, std::string>& extra = {}) {
    return fill(fill(text, extra, false), common);
  };
  // Linear weights: PyTorch's (out, in) for the reference kernels, packed (in, out) for the fast ones.
  auto linear_weight = [&](const std::string& name) { return packed_linear_weights ? packed_weight_id(name) : weight_id(name); };
  const std::string mask_kernel = spec.mask == host::MaskKind::kFixed ? "mask_fixed" : "mask_adaptive";

  Graph g;
  g.tensors = {
      {"input", 8 * m * static_cast<std::size_t>(f), "(8, n, " + std::to_string(f) + ")"},
      {"spatial_e", m * 64, "(n, 64)"},
      {"spatial_q", m * 64, "(n, 64)"},
      {"spatial_k", m * 64, "(n, 64)"},
      {"temporal_e", 8 * 64, "(8, 64)"},
      {"temporal_q", 8 * 64, "(8, 64)"},
      {"temporal_k", 8 * 64, "(8, 64)"},
      {"spatial_maps", 8 * 4 * m * m, "(8, 4, n, n)"},
      {"mask_tile", 4 * m * m, "(4, n, n)"},
      {"spatial_adjacency", 8 * 4 * m * m, "(8, 4, n, n)"},
      {"temporal_maps", m * 4 * 64, "(n, 4, 8, 8)"},
      {"tmask_tile_a", 4 * 64, "(4, 8, 8)"},
      {"tmask_tile_b", 4 * 64, "(4, 8, 8)"},
      {"hidden", m * 4 * 8 * 16, "(n, 4, 8, 16)"},
      {"branch_tile", 8 * m * 16, "(8, n, 16) or (n, 8, 16)"},
      {"gcn_agg", rows * 16, "(rows, <= 16)"},
      {"gcn_rows", rows * 16, "(rows, 16)"},
      {"tcn_image", 8 * 4 * 16, "(8, 4, 16)"},
      {"tcn_a", 12 * 4 * 16, "(12, 4, 16)"},
      {"tcn_b", 12 * 4 * 16, "(12, 4, 16)"},
      {"head_tile", 12 * 4 * 5, "(12, 4, 5)"},
      {"head_mean", 5, "(5)"},
  };
  // The class embedding goes through the Q buffer (free until Q is computed), so each attention
  // needs three (len, 64) buffers; spatial and temporal have their own, sized for their len, so
  // neither stays live across the other's ops.
  auto attention_block = [&](const std::string& branch, const std::string& scratch, const std::string& x,
                             const std::string& len, const std::string& stride, const std::string& motion,
                             const std::string& out) {
    const std::map<std::string, std::string> buffers = {
        {"e", scratch + "_e"}, {"q", scratch + "_q"}, {"kk", scratch + "_k"}, {"x", x}, {"len", len}, {"motion", motion},
        {"stride", stride}, {"out", out}};
    auto with = [&](std::map<std::string, std::string> extra) {
      extra.insert(buffers.begin(), buffers.end());
      return extra;
    };
    std::string s = code("    k::linear(${x}, ${len}, ${motion}, ${stride}, ${we}, ${be}, 64, ${e});\n",
                         with({{"we", linear_weight(branch + ".motion_embed.weight")},
                               {"be", weight_id(branch + ".motion_embed.bias")}}));
    if (classes) {
      s += code("    k::linear(${x} + ${motion}, ${len}, 6, ${stride}, ${wc}, ${bc}, 64, ${q});\n"
                "    k::add(${e}, ${q}, ${len} * 64);\n",
                with({{"wc", linear_weight(branch + ".class_embed.weight")}, {"bc", weight_id(branch + ".class_embed.bias")}}));
    }
    s += code("    k::linear(${e}, ${len}, 64, 64, ${wq}, ${bq}, 64, ${q});\n"
              "    k::linear(${e}, ${len}, 64, 64, ${wk}, ${bk}, 64, ${kk});\n"
              "    k::attention_scores(${q}, ${kk}, ${len}, 4, 16, 8.0f, ${out});\n",
              with({{"wq", linear_weight(branch + ".query.weight")}, {"bq", weight_id(branch + ".query.bias")},
                    {"wk", linear_weight(branch + ".key.weight")}, {"bk", weight_id(branch + ".key.bias")}}));
    return s;
  };
  // FLOPs per attention item besides its motion embedding: class embedding + add, Q and K.
  const double embed = (classes ? 2 * 6 * 64 + 64 : 0) + 2 * 2 * 64 * 64;

  g.ops.push_back({"model input V = (t + 1, dx, dy[, class one-hot]) per step and agent",
                   {},
                   {"input"},
                   code("  build_sgcn_input(scene, ${classes}, input);\n"),
                   {0, 8 * 2, 0}});

  std::string spatial_attention = "  for (int t = 0; t < 8; ++t) {\n" +
                                  attention_block("spatial_attn", "spatial", "input + t * n * ${F} + 1", "n", "${F}", "2",
                                                  "spatial_maps + t * 4 * n * n") +
                                  "  }\n";
  g.ops.push_back({"1. spatial attention per step over agents -> spatial_maps (8, 4, n, n)",
                   {"input"},
                   {"spatial_maps", "spatial_e", "spatial_q", "spatial_k"},
                   code(spatial_attention),
                   {0, 8 * (2 * 2 * 64 + embed), 8 * (4 * 16 * 2 + 4 * 4)}});

  // Step t's fused maps go into its adjacency slot (free until ZeroSoftmax fills it); the seven
  // mask layers ping-pong between that slot and one tile, an odd count, so the mask ends in the
  // tile and ZeroSoftmax writes the slot.
  static_assert(host::kSgcnMaskLayers % 2 == 1, "the spatial mask must end in the tile");
  std::string result;
  const std::string slot = "spatial_adjacency + t * 4 * n * n";
  std::string spatial_mask = "  for (int t = 0; t < 8; ++t) {\n"
                             "    for (int h = 0; h < 4; ++h) {\n"
                             "      k::fusion_channel(spatial_maps + h * n * n, 8, 4 * n * n, n * n, ${wf}, ${bf}, ${sf}[0], t,\n"
                             "                        ${slot} + h * n * n);\n"
                             "    }\n";
  spatial_mask = fill(spatial_mask, {{"wf", weight_id("fusion_conv.weight")}, {"bf", weight_id("fusion_conv.bias")},
                                     {"sf", weight_id("fusion_prelu.weight")}, {"slot", slot}});
  spatial_mask += mask_layers("spatial_mask_layers", slot, "mask_tile", slot, "n", &result);
  spatial_mask += fill("    k::sigmoid(${r}, 4 * n * n);\n"
                       "    k::${mask}(${r}, 4, n, n);\n"
                       "    k::zero_softmax(spatial_maps + t * 4 * n * n, ${r}, 4 * n, n, ${slot});\n"
                       "  }\n",
                       {{"r", result}, {"mask", mask_kernel}, {"slot", slot}});
  g.ops.push_back({"3-6. spatial fusion, interaction mask and ZeroSoftmax adjacency, one step at a time in its "
                   "adjacency slot and one tile",
                   {"spatial_maps"},
                   {"spatial_adjacency", "mask_tile"},
                   spatial_mask,
                   {0, 0, 8 * 4 * (2 * 8 + 2 + 7 * (2 * 4 * 6 + 4) + 8 + 6)}});

  std::string temporal_attention = "  for (int i = 0; i < n; ++i) {\n" +
                                   attention_block("temporal_attn", "temporal", "input + i * ${F}", "8", "n * ${F}", "3",
                                                   "temporal_maps + i * 4 * 64") +
                                   "  }\n";
  g.ops.push_back({"2. temporal attention per agent over steps -> temporal_maps (n, 4, 8, 8)",
                   {"input"},
                   {"temporal_maps", "temporal_e", "temporal_q", "temporal_k"},
                   code(temporal_attention),
                   {0, 8 * (2 * 3 * 64 + embed) + 4 * 64 * (16 * 2 + 4), 0}});

  std::string temporal_mask = "  for (int i = 0; i < n; ++i) {\n";
  temporal_mask += mask_layers("temporal_mask_layers", "temporal_maps + i * 4 * 64", "tmask_tile_a", "tmask_tile_b", "8",
                               &result);
  temporal_mask += fill("    k::sigmoid(${r}, 4 * 64);\n"
                        "    k::${mask}(${r}, 4, 8, 8);\n"
                        "    k::zero_softmax(temporal_maps + i * 4 * 64, ${r}, 4 * 8, 8, temporal_maps + i * 4 * 64);\n"
                        "  }\n",
                        {{"r", result}, {"mask", mask_kernel}});
  g.ops.push_back({"4-6. temporal interaction mask and adjacency per agent; the adjacency replaces the maps in place",
                   {"temporal_maps"},
                   {"temporal_maps", "tmask_tile_a", "tmask_tile_b"},
                   temporal_mask,
                   {0, 4 * 64 * (7 * (2 * 4 * 6 + 4) + 8 + 6), 0}});

  // 7. The two graph-convolution branches, one head at a time, so only one head's (8 x n x 16)
  // maps are live besides H. Pass 1 accumulates H = head_mix(ST) over the input heads in
  // ascending order (conv1x1's own sum order, term by term); pass 2 adds TS head by head.
  g.ops.push_back(
      {"7. ST branch per head (spatial, then temporal in place), H[.][h'] += head_mix[h'][h] ST_h",
       {"spatial_adjacency", "temporal_maps", "input"},
       {"hidden", "branch_tile", "gcn_agg", "gcn_rows"},
       code("  k::zero(hidden, n * 4 * 8 * 16);\n"
            "  for (int h = 0; h < 4; ++h) {\n"
            "    for (int t = 0; t < 8; ++t) {\n"
            "      k::aggregate(spatial_adjacency + (t * 4 + h) * n * n, n, n, input + t * n * ${F} + 1, ${F}, ${XF}, gcn_agg);\n"
            "      k::linear_prelu(gcn_agg, n, ${XF}, ${ws}, nullptr, 16, ${ss}[0], branch_tile + t * n * 16);\n"
            "    }\n"
            "    for (int i = 0; i < n; ++i) {\n"
            "      k::aggregate(temporal_maps + (i * 4 + h) * 64, 8, 8, branch_tile + i * 16, n * 16, 16, gcn_agg);\n"
            "      k::linear_prelu(gcn_agg, 8, 16, ${wt}, nullptr, 16, ${st}[0], gcn_rows);\n"
            "      k::copy_rows(gcn_rows, 8, 16, 16, branch_tile + i * 16, n * 16);\n"
            "    }\n"
            "    for (int i = 0; i < n; ++i) {\n"
            "      for (int o = 0; o < 4; ++o) {\n"
            "        for (int t = 0; t < 8; ++t) {\n"
            "          k::axpy(hidden + ((i * 4 + o) * 8 + t) * 16, ${wm}[o * 4 + h], branch_tile + (t * n + i) * 16, 16);\n"
            "        }\n"
            "      }\n"
            "    }\n"
            "  }\n",
            {{"ws", linear_weight("gcn_st_spatial.linear.weight")}, {"ss", weight_id("gcn_st_spatial.prelu.weight")},
             {"wt", linear_weight("gcn_st_temporal.linear.weight")}, {"st", weight_id("gcn_st_temporal.prelu.weight")},
             {"wm", weight_id("head_mix.weight")}}),
       {0, 32.0 * (2 * xf * 16 + 1) + 4.0 * (2 * 64 * 16 + 2 * 8 * 16 * 16 + 8 * 16) + 8.0 * 4 * 16 * 2 * 4,
        32.0 * 2 * xf}});

  g.ops.push_back(
      {"7. TS branch per head (temporal, then spatial in place), H[.][h] += TS_h",
       {"spatial_adjacency", "temporal_maps", "input", "hidden"},
       {"hidden", "branch_tile", "gcn_agg", "gcn_rows"},
       code("  for (int h = 0; h < 4; ++h) {\n"
            "    for (int i = 0; i < n; ++i) {\n"
            "      k::aggregate(temporal_maps + (i * 4 + h) * 64, 8, 8, input + i * ${F} + 1, n * ${F}, ${XF}, gcn_agg);\n"
            "      k::linear_prelu(gcn_agg, 8, ${XF}, ${wt}, nullptr, 16, ${st}[0], branch_tile + i * 8 * 16);\n"
            "    }\n"
            "    for (int t = 0; t < 8; ++t) {\n"
            "      k::aggregate(spatial_adjacency + (t * 4 + h) * n * n, n, n, branch_tile + t * 16, 8 * 16, 16, gcn_agg);\n"
            "      k::linear_prelu(gcn_agg, n, 16, ${ws}, nullptr, 16, ${ss}[0], gcn_rows);\n"
            "      k::copy_rows(gcn_rows, n, 16, 16, branch_tile + t * 16, 8 * 16);\n"
            "    }\n"
            "    for (int i = 0; i < n; ++i) k::add(hidden + (i * 4 + h) * 8 * 16, branch_tile + i * 8 * 16, 8 * 16);\n"
            "  }\n",
            {{"wt", linear_weight("gcn_ts_temporal.linear.weight")}, {"st", weight_id("gcn_ts_temporal.prelu.weight")},
             {"ws", linear_weight("gcn_ts_spatial.linear.weight")}, {"ss", weight_id("gcn_ts_spatial.prelu.weight")}}),
       {0, 4.0 * (2 * 64 * xf + 2 * 8 * xf * 16 + 8 * 16) + 32.0 * (2 * 16 * 16 + 16) + 8.0 * 4 * 16, 32.0 * 2 * 16}});

  std::string tcn = "  for (int i = 0; i < n; ++i) {\n"
                    "    for (int h = 0; h < 4; ++h) k::copy_rows(hidden + (i * 4 + h) * 8 * 16, 8, 16, 16, tcn_image + h * 16, 4 * 16);\n";
  tcn += fill("    k::conv3x3_prelu(tcn_image, 8, 4, 16, ${w}, ${b}, 12, ${s}[0], false, tcn_a);\n",
              {{"w", weight_id("tcn.0.conv.weight")}, {"b", weight_id("tcn.0.conv.bias")}, {"s", weight_id("tcn.0.prelu.weight")}});
  std::string in = "tcn_a";
  for (int l = 1; l < host::kSgcnTcnLayers; ++l) {
    const std::string out = in == "tcn_a" ? "tcn_b" : "tcn_a";
    const std::string p = "tcn." + std::to_string(l);
    tcn += fill("    k::conv3x3_prelu(${in}, 12, 4, 16, ${w}, ${b}, 12, ${s}[0], true, ${out});\n",
                {{"in", in}, {"out", out}, {"w", weight_id(p + ".conv.weight")}, {"b", weight_id(p + ".conv.bias")},
                 {"s", weight_id(p + ".prelu.weight")}});
    in = out;
  }
  tcn += fill("    k::linear(${in}, 12 * 4, 16, 16, ${w}, ${b}, 5, head_tile);\n"
              "    for (int p = 0; p < 12; ++p) {\n"
              "      k::mean_of(head_tile + p * 4 * 5, 4, 5, 5, head_mean);\n"
              "      head[p][i] = StepGaussian{head_mean[0], head_mean[1], head_mean[2], head_mean[3], head_mean[4]};\n"
              "    }\n"
              "  }\n",
              {{"in", in}, {"w", linear_weight("output.weight")}, {"b", weight_id("output.bias")}});
  g.ops.push_back({"8-9. TCN on (8 channels, 4 x 16) per agent, output head, mean over heads -> head",
                   {"hidden"},
                   {"tcn_image", "tcn_a", "tcn_b", "head_tile", "head_mean"},
                   tcn,
                   {0, 64.0 * 12 * (2 * 9 * 8 + 2) + 4 * 64.0 * 12 * (2 * 9 * 12 + 3) + 48.0 * (2 * 16 * 5) + 12 * 5 * 4, 0}});
  return g;
}

}  // namespace trajmicro::codegen

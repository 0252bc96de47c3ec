// The SGCN family (SGCN, Multiclass-SGCN) for the code generator: its op graph at a given
// MaxAgents, and the emitted C++ (header + source) for a spec, its weights and an arena plan.
#pragma once

#include <string>

#include "trajmicro/codegen/graph.hpp"
#include "trajmicro/host/sgcn_spec.hpp"

namespace trajmicro::codegen {

inline constexpr int kMinMaxAgents = 1;
inline constexpr int kMaxMaxAgents = 256;  // the (8, 4, N, N) maps alone are 8 MiB there
inline constexpr std::size_t kArenaAlignFloats = 4;
inline constexpr int kMaxCSamples = 1000;  // sample capacity of the C API's prediction struct  // 16 bytes: SSE, NEON and Cortex-M7 LDRD/VLDM

// The forward pass of MODELS.md as ops over arena tensors. The order keeps the arena small: the
// spatial interaction-mask pipeline (fusion, 7 asymmetric convolutions, sigmoid, threshold,
// ZeroSoftmax) runs step by step in two (4, N, N) tiles, so only the attention maps and the
// adjacency of all 8 steps are ever whole; both graph-convolution branches update their (4 heads
// x T x 16) maps in place. With packed_linear_weights the Linear layers name their weights
// packed_weight_id(name): the (in, out) transposes the fast kernels take.
Graph build_sgcn_graph(const host::SgcnSpec& spec, int max_agents, bool packed_linear_weights);
// The emitted array of a weight tensor: "w_" + name with '.' -> '_'; packed ones end in "_io".
std::string weight_id(const std::string& name);
std::string packed_weight_id(const std::string& name);

struct EmitOptions {
  std::string name;              // C++ namespace and file stem, e.g. "mcsgcn_sdd_official_16"
  int max_agents = 16;
  std::string kernels = "ref";   // kernel namespace the code calls: "ref" (scalar reference) or "fast"
  int c_max_samples = 20;        // sample capacity of <name>_c.h's prediction struct (K = 20: the protocol)
  std::string spec_label;        // how the header names the spec file (no absolute paths: reproducible)
  std::string weights_label;
};

struct GeneratedFiles {
  std::string header;  // <name>.hpp
  std::string source;  // <name>.cpp (the C++ forward pass and the C entry points)
  std::string c_header;  // <name>_c.h
  std::string report;  // human-readable footprint and FLOP summary
};

// Throws CodegenError for a bad name, a C sample capacity outside [1, kMaxCSamples], MaxAgents out of [kMinMaxAgents, kMaxMaxAgents], or a weight
// that is NaN or infinite.
GeneratedFiles emit_sgcn(const host::SgcnSpec& spec, const host::SgcnWeights& weights, const EmitOptions& options);

}  // namespace trajmicro::codegen

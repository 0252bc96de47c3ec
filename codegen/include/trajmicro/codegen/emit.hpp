// The shared emitter: a BuiltModel (family.hpp) -> the generated header, source, C header and
// report. The same for every family: arena plan, FLOPs and scratch from the kernel table, weights
// as hex floats, the C++ entry points and their C mirror, the banner.
#pragma once

#include <string>

#include "trajmicro/codegen/family.hpp"
#include "trajmicro/codegen/graph.hpp"

namespace trajmicro::codegen {

// 16 bytes: SSE, NEON and Cortex-M7 LDRD/VLDM.
inline constexpr std::size_t kArenaAlignFloats = 4;
inline constexpr int kMaxCSamples = 1000;  // sample capacity of the C API's prediction struct

struct EmitOptions {
  std::string name;  // C++ namespace and file stem, e.g. "mcsgcn_sdd_official_16"
  int max_agents = 16;
  std::string kernels = "fast";  // kernel namespace the code calls: "fast" (hand-tuned) or "ref" (scalar reference)
  int c_max_samples = 20;        // sample capacity of <name>_c.h's prediction struct (K = 20: the protocol)
  std::string spec_label;        // how the header names the spec file (no absolute paths: reproducible)
  std::string weights_label;
  std::string weights_sha256;
};

struct GeneratedFiles {
  std::string header;    // <name>.hpp
  std::string source;    // <name>.cpp (the C++ forward pass and the C entry points)
  std::string c_header;  // <name>_c.h
  std::string report;    // human-readable footprint and FLOP summary
};

// The emitted array of a weight tensor: "w_" + name with '.' -> '_'; packed ones end in "_io".
std::string weight_id(const std::string& name);
std::string packed_weight_id(const std::string& name);

// Throws CodegenError for a bad name, kernels other than ref / fast, a C sample capacity outside
// [1, kMaxCSamples], or a weight that is NaN or infinite.
GeneratedFiles emit_model(const ModelSource& source, const EmitOptions& options);

}  // namespace trajmicro::codegen

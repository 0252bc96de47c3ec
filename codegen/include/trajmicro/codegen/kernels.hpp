// The kernels the code generator can call: for each, its C++ callee, its parameters with their
// kinds, its FLOPs (from the kernel's own `<kernel>_flops` beside its declaration in
// kernels/include/trajmicro/kernels/reference.hpp) and its stack scratch (fast.hpp's
// k<Kernel>ScratchBytes). The shared kernels are in shared_kernels(); a model family adds its own
// (its input builder, say) to a copy of that table.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "trajmicro/codegen/graph.hpp"

namespace trajmicro::codegen {

enum class Param {
  kIn,            // const float*: an arena tensor, a weight, or nullptr
  kOut,           // float*: an arena tensor, written
  kInOut,         // float*: an arena tensor, read and written in place
  kLinearWeight,  // a Linear layer's weight: (out, in) for the reference kernels, packed (in, out)
                  // for the fast ones; the emitter packs every weight passed here
  kSize,          // int
  kFloat,         // float: a literal or one weight value
  kBool,
  kScene,       // the input scene (const Scene<MaxAgents>&)
  kConditions,  // the forward's conditions (const ForwardConditions<MaxAgents>&)
  kHeadSlot,    // StepGaussian&: one entry of the output head
};

// The arguments of one call by parameter name, for the FLOP formulas.
class CallArgs {
 public:
  CallArgs(const std::vector<std::pair<std::string, Param>>& params, const std::vector<Arg>& args);
  Size size(const std::string& param) const;
  bool present(const std::string& param) const;  // a pointer parameter that is not nullptr
  bool flag(const std::string& param) const;

 private:
  std::map<std::string, const Arg*> by_name_;
};

struct KernelDecl {
  std::string callee;  // what the emitted code calls, e.g. "k::linear"
  std::vector<std::pair<std::string, Param>> params;
  std::function<Size(const CallArgs&)> flops;
  std::size_t scratch_bytes = 0;    // stack blocks of the hand-tuned variant
  bool returns_head_entry = false;  // emitted as `<the kHeadSlot arg> = callee(other args);`
  // The hand-tuned variant's preconditions (fast.hpp): the largest value each size argument may
  // take, at n = MaxAgents; empty when it takes any.
  std::vector<std::pair<std::string, int>> fast_limits = {};
};

class KernelTable {
 public:
  void add(const std::string& id, KernelDecl decl);
  const KernelDecl& at(const std::string& id) const;  // throws CodegenError for an unknown id

 private:
  std::map<std::string, KernelDecl> decls_;
};

// The kernels of kernels/ (namespace alias k: ref or fast) and core's step_gaussian.
KernelTable shared_kernels();

// FLOPs of a statement list as a polynomial in the model's symbolic sizes (loop extents
// multiply their bodies; a call's sizes must not depend on a loop index).
Size count_flops(const KernelTable& kernels, const std::vector<Stmt>& body);
// The largest scratch_bytes of any call in the body.
std::size_t max_scratch_bytes(const KernelTable& kernels, const std::vector<Stmt>& body);
// Throws CodegenError for a call whose size argument, at n = max_agents, exceeds its kernel's
// fast_limits (the hand-tuned kernels' fixed blocks would overflow).
void check_fast_limits(const KernelTable& kernels, const std::vector<Stmt>& body, int max_agents);

}  // namespace trajmicro::codegen

// The code generator's op graph and arena planner.
//
// A Graph is a straight-line list of ops over named float tensors. Each tensor has a maximum size
// (at the model's MaxAgents); each op is a list of statements: kernel calls (a kernel id from the
// kernel table, kernels.hpp, and typed arguments) and loops around them. The emitter prints the
// calls; the planner reads which tensors each op reads and writes from the kernels' parameter
// kinds; FLOPs and scratch come from the kernels' own declarations. A tensor lives from the first
// op that touches it to the last; two tensors whose lifetimes overlap never share arena bytes, all
// others may. In-place updates are expressed by the graph itself (an op that rewrites a tensor it
// reads, where the builder has proved that legal).
#pragma once

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "trajmicro/codegen/size.hpp"

namespace trajmicro::codegen {

class CodegenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Tensor {
  std::string name;    // a C++ identifier: the emitted pointer's name
  std::size_t floats;  // capacity at MaxAgents
  std::string shape;   // for the emitted comment, e.g. "(8, 4, n, n)"
};

// One argument of a kernel call. Which kinds a parameter takes is the kernel's declaration.
struct Arg {
  enum class Kind {
    kTensor,       // arena tensor `name` + offset (floats)
    kWeight,       // weight tensor `name` (spec name) + offset
    kNull,         // nullptr (an optional pointer, e.g. no bias)
    kSize,         // an int expression
    kReal,         // a float literal
    kWeightValue,  // one float of weight tensor `name`, at index `value`
    kBool,
    kScene,       // the validated input scene
    kConditions,  // its validated ForwardConditions (goal-conditioned families)
    kHeadSlot,    // head[value][agent]: one step and agent of the output
  };
  Kind kind = Kind::kNull;
  std::string name;
  Size value;  // offset, size, index or step
  Size agent;  // kHeadSlot only
  float real = 0.0f;
  bool flag = false;
};

Arg tensor(const std::string& name, const Size& offset = 0);
Arg weight(const std::string& name, const Size& offset = 0);
Arg null();
Arg size(const Size& value);
Arg real(float value);
Arg weight_value(const std::string& name, const Size& index = 0);
Arg flag(bool value);
Arg scene();
Arg conditions();
Arg head_slot(const Size& step, const Size& agent);

struct Call {
  std::string kernel;  // an id of the kernel table
  std::vector<Arg> args;
};

struct Stmt;
// for (int index = 0; index < extent; ++index) { body }
struct Loop {
  std::string index;
  Size extent;
  std::vector<Stmt> body;
};
struct Stmt {
  Stmt(Call c) : is_loop(false), call(std::move(c)) {}  // NOLINT: a call is a statement
  Stmt(Loop l) : is_loop(true), loop(std::move(l)) {}   // NOLINT: so is a loop
  bool is_loop;
  Call call;
  Loop loop;
};

Call call(const std::string& kernel, std::vector<Arg> args);
Loop loop(const std::string& index, const Size& extent, std::vector<Stmt> body);

struct Op {
  std::string title;               // one line, becomes the comment above the block
  std::vector<std::string> reads;  // tensor names (derived from the body by make_op)
  std::vector<std::string> writes;
  std::vector<Stmt> body;
};

class KernelTable;
// An op whose reads and writes are those of its calls' tensor arguments, by parameter kind; checks
// every call against its kernel's declaration (throws CodegenError).
Op make_op(const KernelTable& kernels, std::string title, std::vector<Stmt> body);

struct Graph {
  std::vector<Tensor> tensors;
  std::vector<Op> ops;

  const Tensor& tensor(const std::string& name) const;
};

struct Lifetime {
  int first = -1, last = -1;  // op indices, inclusive
};

struct MemoryPlan {
  std::size_t align_floats = 4;
  std::map<std::string, std::size_t> offset;  // in floats, multiples of align_floats
  std::map<std::string, Lifetime> lifetime;
  std::size_t arena_floats = 0;           // the planned arena
  std::size_t unshared_floats = 0;        // sum of all tensors (no reuse), for the report
  std::string peak_op;                    // the op at which the live tensors are largest
  std::vector<std::string> peak_tensors;  // live there, largest first
};

// Lifetimes from the op list; throws CodegenError for an unknown or unused tensor, or one that is
// read before any op writes it.
std::map<std::string, Lifetime> tensor_lifetimes(const Graph& graph);

// Greedy placement: tensors largest first (ties: earlier first, then by name, so the plan is
// deterministic), each at the lowest aligned offset that overlaps no placed tensor whose lifetime
// overlaps its own.
MemoryPlan plan_arena(const Graph& graph, std::size_t align_floats);

// Throws CodegenError if two tensors with overlapping lifetimes overlap in the arena, an offset is
// misaligned, or a tensor runs past the arena.
void check_plan(const Graph& graph, const MemoryPlan& plan);

}  // namespace trajmicro::codegen

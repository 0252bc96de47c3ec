// The code generator's op graph and arena planner.
//
// A Graph is a straight-line list of ops over named float tensors. Each tensor has a maximum size
// (at the model's MaxAgents); each op is a block of emitted C++ that reads and writes some
// tensors. A tensor lives from the first op that touches it to the last; two tensors whose
// lifetimes overlap never share arena bytes, all others may. In-place updates are expressed by the
// graph itself (an op that rewrites a tensor it reads, where the builder has proved that legal).
#pragma once

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace trajmicro::codegen {

class CodegenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Tensor {
  std::string name;   // a C++ identifier: the emitted pointer's name
  std::size_t floats; // capacity at MaxAgents
  std::string shape;  // for the emitted comment, e.g. "(8, 4, n, n)"
};

// Floating-point operations of an op as a polynomial in the live agent count n.
struct Flops {
  double c0 = 0, c1 = 0, c2 = 0;
  double at(double n) const { return c0 + c1 * n + c2 * n * n; }
  Flops& operator+=(const Flops& o) {
    c0 += o.c0;
    c1 += o.c1;
    c2 += o.c2;
    return *this;
  }
};

struct Op {
  std::string title;               // one line, becomes the comment above the block
  std::vector<std::string> reads;  // tensor names
  std::vector<std::string> writes;
  std::string code;                // the block, indented by two spaces, using the tensor names
  Flops flops;
};

struct Graph {
  std::vector<Tensor> tensors;
  std::vector<Op> ops;

  const Tensor& tensor(const std::string& name) const;
  Flops total_flops() const;
};

struct Lifetime {
  int first = -1, last = -1;  // op indices, inclusive
};

struct MemoryPlan {
  std::size_t align_floats = 4;
  std::map<std::string, std::size_t> offset;  // in floats, multiples of align_floats
  std::map<std::string, Lifetime> lifetime;
  std::size_t arena_floats = 0;               // the planned arena
  std::size_t unshared_floats = 0;            // sum of all tensors (no reuse), for the report
  std::string peak_op;                        // the op at which the live tensors are largest
  std::vector<std::string> peak_tensors;      // live there, largest first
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

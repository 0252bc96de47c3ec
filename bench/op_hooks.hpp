// Per-op timing hooks for a generated model compiled with TRAJMICRO_OP_HOOKS="op_hooks.hpp"
// (codegen's source text runs TRAJMICRO_OP_BEGIN(op) / TRAJMICRO_OP_END(op) around each op of the
// forward). While op_times().on, each op's wall time adds to op_times().seconds[op]. Host
// benchmarks only: a clock read costs tens of nanoseconds, against ops of microseconds or more.
#pragma once

#include <chrono>

namespace trajmicro::bench {

inline constexpr int kMaxTimedOps = 16;

struct OpTimes {
  bool on = false;
  double seconds[kMaxTimedOps] = {};
  std::chrono::steady_clock::time_point began{};
};

inline OpTimes& op_times() {
  static OpTimes times;
  return times;
}
inline void op_begin() {
  OpTimes& t = op_times();
  if (t.on) t.began = std::chrono::steady_clock::now();
}
inline void op_end(int op) {
  OpTimes& t = op_times();
  if (t.on && op < kMaxTimedOps) {
    t.seconds[op] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t.began).count();
  }
}

}  // namespace trajmicro::bench

#define TRAJMICRO_OP_BEGIN(op) ::trajmicro::bench::op_begin()
#define TRAJMICRO_OP_END(op) ::trajmicro::bench::op_end(op)

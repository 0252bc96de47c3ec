// FNV-1a digest of a predictor's raw head (the five numbers per step and agent, as bits), for the
// bit-exactness checks that compare builds, targets and installed packages. Firmware-safe.
#pragma once

#include <cstdint>

#include "trajmicro/prediction.hpp"

namespace trajmicro::test {

class OutputDigest {
 public:
  template <int MaxAgents>
  void add(const StepGaussian (&head)[kPredLen][MaxAgents], int n) {
    for (int p = 0; p < kPredLen; ++p) {
      for (int i = 0; i < n; ++i) {
        const StepGaussian& g = head[p][i];
        add_float(g.mean_dx);
        add_float(g.mean_dy);
        add_float(g.log_sx);
        add_float(g.log_sy);
        add_float(g.rho_raw);
      }
    }
  }
  std::uint32_t value() const { return hash_; }

 private:
  void add_float(float v) {
    std::uint32_t b;
    __builtin_memcpy(&b, &v, sizeof b);
    for (int byte = 0; byte < 4; ++byte) {
      hash_ ^= (b >> (8 * byte)) & 0xffu;
      hash_ *= 16777619u;
    }
  }
  std::uint32_t hash_ = 2166136261u;
};

}  // namespace trajmicro::test

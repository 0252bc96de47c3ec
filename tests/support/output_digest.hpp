// FNV-1a digest (fnv1a.hpp) of a predictor's raw head (the five numbers per step and agent, as bits), for the
// bit-exactness checks that compare builds, targets and installed packages. Firmware-safe.
#pragma once

#include <cstdint>

#include "fnv1a.hpp"
#include "trajmicro/prediction.hpp"

namespace trajmicro::test {

class OutputDigest {
 public:
  template <int MaxAgents>
  void add(const StepGaussian (&head)[kPredLen][MaxAgents], int n) {
    for (int p = 0; p < kPredLen; ++p) {
      for (int i = 0; i < n; ++i) {
        const StepGaussian& g = head[p][i];
        hash_.add_float(g.mean_dx);
        hash_.add_float(g.mean_dy);
        hash_.add_float(g.log_sx);
        hash_.add_float(g.log_sy);
        hash_.add_float(g.rho_raw);
      }
    }
  }
  std::uint32_t value() const { return hash_.value(); }

 private:
  Fnv1a hash_;
};

}  // namespace trajmicro::test

#include "trajmicro/models/linear/reference.hpp"

#include "trajmicro/kernels/reference.hpp"
#include "trajmicro/prediction.hpp"

namespace trajmicro::host {

std::vector<float> linear_reference(const ModelWeights& weights, const std::vector<float>& x, int n) {
  constexpr int kOutputs = kPredLen * kStepGaussianFloats;
  std::vector<float> y(static_cast<std::size_t>(n * kOutputs));
  kernels::ref::linear(x.data(), n, kLinearInputs, kLinearInputs, weights.data("head.weight"),
                       weights.data("head.bias"), kOutputs, y.data());
  std::vector<float> out(y.size());
  for (int i = 0; i < n; ++i) {
    for (int p = 0; p < kPredLen; ++p) {
      for (int c = 0; c < kStepGaussianFloats; ++c) {
        out[static_cast<std::size_t>((p * n + i) * kStepGaussianFloats + c)] =
            y[static_cast<std::size_t>(i * kOutputs + p * kStepGaussianFloats + c)];
      }
    }
  }
  return out;
}

}  // namespace trajmicro::host

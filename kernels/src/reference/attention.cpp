// Reference attention scores: plain loops in exactly the order reference.hpp states.
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::kernels::ref {

void attention_scores(const float* q, const float* k, int len, int heads, int head_dim, float scale, float* scores) {
  const int width = heads * head_dim;
  for (int h = 0; h < heads; ++h) {
    for (int i = 0; i < len; ++i) {
      float* row = scores + (h * len + i) * len;
      for (int j = 0; j < len; ++j) {
        float dot = 0.0f;
        for (int c = 0; c < head_dim; ++c) dot += q[i * width + h * head_dim + c] * k[j * width + h * head_dim + c];
        row[j] = dot / scale;
      }
      softmax_row(row, len);
    }
  }
}

void attention_context(const float* probs, const float* v, int len, int heads, int head_dim, float* out) {
  const int width = heads * head_dim;
  for (int h = 0; h < heads; ++h) {
    for (int i = 0; i < len; ++i) {
      const float* p = probs + (h * len + i) * len;
      for (int c = 0; c < head_dim; ++c) {
        float acc = 0.0f;
        for (int j = 0; j < len; ++j) acc += p[j] * v[j * width + h * head_dim + c];
        out[i * width + h * head_dim + c] = acc;
      }
    }
  }
}

}  // namespace trajmicro::kernels::ref

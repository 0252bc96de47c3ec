// Hand-tuned kernels (fast.hpp). Every loop nest is the reference's with the reduction loop moved
// outside the loop over independent outputs; the accumulators live in small fixed-size arrays or
// in the output itself, so the compiler vectorises the innermost loop without touching any sum's
// order. The comments name the reference loop each one reorders.
#include "trajmicro/kernels/fast.hpp"

namespace trajmicro::kernels::fast {
namespace {

inline float prelu(float v, float slope) { return v > 0.0f ? v : slope * v; }
inline int max_int(int a, int b) { return a > b ? a : b; }
inline int min_int(int a, int b) { return a < b ? a : b; }

// 3x3 convolution of one output channel, one row; Width > 0 fixes the row length at compile time.
template <int Width>
void conv3x3_row(const float* __restrict x, int in_channels, int height, int width_runtime, const float* __restrict w,
                 int r, float* __restrict acc) {
  const int width = Width > 0 ? Width : width_runtime;
  const int plane = height * width;
  for (int c = 0; c < width; ++c) acc[c] = 0.0f;
  for (int ci = 0; ci < in_channels; ++ci) {
    for (int kr = 0; kr < 3; ++kr) {
      const int rr = r + kr - 1;
      if (rr < 0 || rr >= height) continue;
      const float* row = x + ci * plane + rr * width;
      for (int kc = 0; kc < 3; ++kc) {
        const float wv = w[(ci * 3 + kr) * 3 + kc];
        // Output columns whose tap c + kc - 1 is inside the row.
        const int lo = max_int(0, 1 - kc), hi = min_int(width, width + 1 - kc);
        for (int c = lo; c < hi; ++c) acc[c] += wv * row[c + kc - 1];
      }
    }
  }
}

template <int Width>
void conv3x3_prelu_impl(const float* __restrict x, int in_channels, int height, int width_runtime,
                        const float* __restrict w, const float* __restrict b, int out_channels, float slope,
                        bool residual, float* __restrict y) {
  const int width = Width > 0 ? Width : width_runtime;
  const int plane = height * width;
  float acc[Width > 0 ? Width : kMaxRowLength];
  for (int co = 0; co < out_channels; ++co) {
    for (int r = 0; r < height; ++r) {
      conv3x3_row<Width>(x, in_channels, height, width, w + co * in_channels * 9, r, acc);
      float* out = y + co * plane + r * width;
      const float* skip = x + co * plane + r * width;
      for (int c = 0; c < width; ++c) {
        const float v = prelu(acc[c] + b[co], slope);
        out[c] = residual ? v + skip[c] : v;
      }
    }
  }
}

}  // namespace

// Reference: for r, o: sum over k. Here: for r: for k: for o (outputs side by side).
void linear(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b, int out, float* y) {
  for (int r = 0; r < rows; ++r) {
    float* __restrict acc = y + r * out;
    for (int o = 0; o < out; ++o) acc[o] = 0.0f;
    for (int k = 0; k < in; ++k) {
      const float xv = x[r * x_row_stride + k];
      const float* __restrict wk = w_io + k * out;
      for (int o = 0; o < out; ++o) acc[o] += xv * wk[o];
    }
    if (b != nullptr) {
      for (int o = 0; o < out; ++o) acc[o] = acc[o] + b[o];
    }
  }
}

void linear_prelu(const float* x, int rows, int in, const float* w_io, const float* b, int out, float slope, float* y) {
  linear(x, rows, in, in, w_io, b, out, y);
  for (int i = 0; i < rows * out; ++i) y[i] = prelu(y[i], slope);
}

// Reference: for h, i, j: dot over c. Here: for h, blocks of 16 keys (transposed into a 1 KiB
// tile), for i: for c: for j in the block; then the softmax of each row as in the reference.
void attention_scores(const float* q, const float* k, int len, int heads, int head_dim, float scale, float* scores) {
  constexpr int kBlock = 16;
  constexpr int kMaxHeadDim = 64;
  const int width = heads * head_dim;
  float kt[kMaxHeadDim * kBlock];
  float acc[kBlock];
  for (int h = 0; h < heads; ++h) {
    for (int j0 = 0; j0 < len; j0 += kBlock) {
      const int nj = min_int(kBlock, len - j0);
      for (int jj = 0; jj < nj; ++jj) {
        for (int c = 0; c < head_dim; ++c) kt[c * kBlock + jj] = k[(j0 + jj) * width + h * head_dim + c];
      }
      for (int i = 0; i < len; ++i) {
        for (int jj = 0; jj < kBlock; ++jj) acc[jj] = 0.0f;
        const float* qi = q + i * width + h * head_dim;
        for (int c = 0; c < head_dim; ++c) {
          const float qv = qi[c];
          for (int jj = 0; jj < kBlock; ++jj) acc[jj] += qv * kt[c * kBlock + jj];
        }
        float* row = scores + (h * len + i) * len + j0;
        for (int jj = 0; jj < nj; ++jj) row[jj] = acc[jj] / scale;
      }
    }
    for (int i = 0; i < len; ++i) ref::softmax_row(scores + (h * len + i) * len, len);
  }
}

// Reference: for co, p: sum over ci. Here: for co, chunks of 64 positions: for ci: for p.
void conv1x1(const float* x, int in_channels, int x_channel_stride, int plane, const float* w, const float* b,
             int out_channels, int y_channel_stride, float* y) {
  constexpr int kChunk = 64;
  float acc[kChunk];
  for (int co = 0; co < out_channels; ++co) {
    for (int p0 = 0; p0 < plane; p0 += kChunk) {
      const int np = min_int(kChunk, plane - p0);
      for (int p = 0; p < kChunk; ++p) acc[p] = 0.0f;
      for (int ci = 0; ci < in_channels; ++ci) {
        const float wv = w[co * in_channels + ci];
        const float* xs = x + ci * x_channel_stride + p0;
        for (int p = 0; p < np; ++p) acc[p] += wv * xs[p];
      }
      float* out = y + co * y_channel_stride + p0;
      if (b != nullptr) {
        for (int p = 0; p < np; ++p) out[p] = acc[p] + b[co];
      } else {
        for (int p = 0; p < np; ++p) out[p] = acc[p];
      }
    }
  }
}

void fusion_channel(const float* x, int channels, int x_channel_stride, int plane, const float* w, const float* b,
                    float slope, int c, float* y) {
  conv1x1(x, channels, x_channel_stride, plane, w + c * channels, b + c, 1, plane, y);
  const float* own = x + c * x_channel_stride;
  for (int p = 0; p < plane; ++p) y[p] = prelu(y[p], slope) + own[p];
}

// Reference: for co, r, c: the 1x3 sum over (ci, kc), the 3x1 sum over (ci, kr). Here: for co, r:
// both sums for the whole row at once, the row's columns side by side.
void asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y) {
  const int plane = height * width;
  float c13[kMaxRowLength];
  float c31[kMaxRowLength];
  for (int co = 0; co < channels; ++co) {
    for (int r = 0; r < height; ++r) {
      for (int c = 0; c < width; ++c) c13[c] = 0.0f;
      for (int ci = 0; ci < channels; ++ci) {
        const float* row = x + ci * plane + r * width;
        for (int kc = 0; kc < 3; ++kc) {
          const float wv = w13[(co * channels + ci) * 3 + kc];
          const int lo = max_int(0, 1 - kc), hi = min_int(width, width + 1 - kc);
          for (int c = lo; c < hi; ++c) c13[c] += wv * row[c + kc - 1];
        }
      }
      for (int c = 0; c < width; ++c) c31[c] = 0.0f;
      for (int ci = 0; ci < channels; ++ci) {
        for (int kr = 0; kr < 3; ++kr) {
          const int rr = r + kr - 1;
          if (rr < 0 || rr >= height) continue;
          const float wv = w31[(co * channels + ci) * 3 + kr];
          const float* row = x + ci * plane + rr * width;
          for (int c = 0; c < width; ++c) c31[c] += wv * row[c];
        }
      }
      const float bias = b13[co];
      const float* own = x + co * plane + r * width;
      float* out = y + co * plane + r * width;
      for (int c = 0; c < width; ++c) out[c] = prelu((c13[c] + bias) + c31[c], slope) + own[c];
    }
  }
}

// Reference: for i, f: sum over j. Here: for i: for j with z != 0: for f.
void aggregate(const float* z, int rows, int len, const float* x, int x_row_stride, int features, float* y) {
  for (int i = 0; i < rows; ++i) {
    float* __restrict acc = y + i * features;
    for (int f = 0; f < features; ++f) acc[f] = 0.0f;
    for (int j = 0; j < len; ++j) {
      const float zv = z[i * len + j];
      if (zv == 0.0f) continue;  // exact zero of the sparse mask: adds nothing (see reference.hpp)
      const float* __restrict xj = x + j * x_row_stride;
      for (int f = 0; f < features; ++f) acc[f] += zv * xj[f];
    }
  }
}

void conv3x3_prelu(const float* x, int in_channels, int height, int width, const float* w, const float* b,
                   int out_channels, float slope, bool residual, float* y) {
  if (width == 16) {
    conv3x3_prelu_impl<16>(x, in_channels, height, width, w, b, out_channels, slope, residual, y);
  } else {
    conv3x3_prelu_impl<0>(x, in_channels, height, width, w, b, out_channels, slope, residual, y);
  }
}

}  // namespace trajmicro::kernels::fast

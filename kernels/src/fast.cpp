// Hand-tuned kernels (fast.hpp). Every loop nest is the reference's with the reduction loop moved
// outside the loop over independent outputs; the accumulators live in small fixed-size arrays or
// in the output itself, so the compiler vectorises the innermost loop without touching any sum's
// order. The comments name the reference loop each one reorders.
#include "trajmicro/kernels/fast.hpp"

#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::fast {
namespace {

inline float prelu(float v, float slope) { return v > 0.0f ? v : slope * v; }
inline int max_int(int a, int b) { return a > b ? a : b; }
inline int min_int(int a, int b) { return a < b ? a : b; }

// 4-lane float vectors (GCC/Clang vector extensions): element-wise IEEE operations, so a lane
// computes exactly what the scalar code computes. SSE on x86-64, NEON on Arm, plain scalar code
// where the target has no float SIMD (Cortex-M4F).
typedef float V4 __attribute__((vector_size(16)));
inline V4 load4(const float* p) {
  V4 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline V4 splat4(float s) { return V4{s, s, s, s}; }
// Lane-wise mask ? a : b for a comparison result (all-ones or all-zero lanes): exact, bitwise.
typedef int V4i __attribute__((vector_size(16)));
inline V4 select4(V4i mask, V4 a, V4 b) {
  V4i ai, bi;
  __builtin_memcpy(&ai, &a, sizeof a);
  __builtin_memcpy(&bi, &b, sizeof b);
  const V4i bits = (mask & ai) | (~mask & bi);
  V4 out;
  __builtin_memcpy(&out, &bits, sizeof out);
  return out;
}

// 3x3 convolution on rows of 16, three output channels at a time (12 vector accumulators: each
// input vector feeds three sums, each weight broadcast four). The input is first copied into
// zero-bordered rows of 18 (at most kMaxPaddedRows of them, 4.6 KiB of stack), so all three column
// taps run over the full row: a border tap adds w * 0 = +-0, which leaves the sum unchanged (it
// starts at +0 and never becomes -0; the weights are finite), exactly like the reference's skipped
// tap.
constexpr int kMaxPaddedRows = 64;
void conv3x3_prelu_rows16(const float* __restrict x, int in_channels, int height, const float* __restrict w,
                          const float* __restrict b, int out_channels, float slope, bool residual,
                          float* __restrict y) {
  constexpr int kW = 16;
  constexpr int kBlock = 3;
  const int plane = height * kW;
  float padded[kMaxPaddedRows][kW + 2];
  for (int row = 0; row < in_channels * height; ++row) {
    padded[row][0] = 0.0f;
    __builtin_memcpy(&padded[row][1], x + row * kW, kW * sizeof(float));
    padded[row][kW + 1] = 0.0f;
  }
  for (int co = 0; co < out_channels; co += kBlock) {
    const int count = min_int(kBlock, out_channels - co);
    const float* wc[kBlock];
    for (int k = 0; k < kBlock; ++k) wc[k] = w + (co + min_int(k, count - 1)) * in_channels * 9;
    for (int r = 0; r < height; ++r) {
      V4 acc[kBlock][4] = {};
      for (int ci = 0; ci < in_channels; ++ci) {
        for (int kr = 0; kr < 3; ++kr) {
          const int rr = r + kr - 1;
          if (rr < 0 || rr >= height) continue;
          const float* row = padded[ci * height + rr];
          const int tap = (ci * 3 + kr) * 3;
          for (int kc = 0; kc < 3; ++kc) {
            const V4 s0 = splat4(wc[0][tap + kc]), s1 = splat4(wc[1][tap + kc]), s2 = splat4(wc[2][tap + kc]);
            for (int j = 0; j < 4; ++j) {
              const V4 xv = load4(row + kc + 4 * j);
              acc[0][j] = acc[0][j] + s0 * xv;
              acc[1][j] = acc[1][j] + s1 * xv;
              acc[2][j] = acc[2][j] + s2 * xv;
            }
          }
        }
      }
      for (int k = 0; k < count; ++k) {
        const int channel = co + k;
        float* out = y + channel * plane + r * kW;
        const float* skip = x + channel * plane + r * kW;
        for (int c = 0; c < kW; ++c) {
          const float v = prelu(acc[k][c / 4][c % 4] + b[channel], slope);
          out[c] = residual ? v + skip[c] : v;
        }
      }
    }
  }
}

// Any width: the reference's loop nest with the columns innermost and the border taps skipped.
void conv3x3_prelu_any(const float* __restrict x, int in_channels, int height, int width, const float* __restrict w,
                       const float* __restrict b, int out_channels, float slope, bool residual, float* __restrict y) {
  const int plane = height * width;
  float acc[kMaxRowLength];
  for (int co = 0; co < out_channels; ++co) {
    for (int r = 0; r < height; ++r) {
      for (int c = 0; c < width; ++c) acc[c] = 0.0f;
      for (int ci = 0; ci < in_channels; ++ci) {
        for (int kr = 0; kr < 3; ++kr) {
          const int rr = r + kr - 1;
          if (rr < 0 || rr >= height) continue;
          const float* row = x + ci * plane + rr * width;
          for (int kc = 0; kc < 3; ++kc) {
            const float wv = w[((co * in_channels + ci) * 3 + kr) * 3 + kc];
            const int lo = max_int(0, 1 - kc), hi = min_int(width, width + 1 - kc);
            for (int c = lo; c < hi; ++c) acc[c] += wv * row[c + kc - 1];
          }
        }
      }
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

// Reference: for r, o: sum over k. Here, when out is a multiple of 16: blocks of 16 outputs (4
// vectors) for two rows at a time, so each packed weight vector feeds two rows; otherwise for r:
// for k: for o (outputs side by side).
void linear(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b, int out, float* y) {
  if (out % 16 == 0) {
    for (int o0 = 0; o0 < out; o0 += 16) {
      for (int r = 0; r < rows; r += 2) {
        const bool pair = r + 1 < rows;
        const float* x0 = x + r * x_row_stride;
        const float* x1 = pair ? x0 + x_row_stride : x0;
        V4 acc0[4] = {}, acc1[4] = {};
        for (int k = 0; k < in; ++k) {
          const V4 s0 = splat4(x0[k]), s1 = splat4(x1[k]);
          const float* wk = w_io + k * out + o0;
          for (int j = 0; j < 4; ++j) {
            const V4 wv = load4(wk + 4 * j);
            acc0[j] = acc0[j] + s0 * wv;
            acc1[j] = acc1[j] + s1 * wv;
          }
        }
        for (int j = 0; j < 4; ++j) {
          if (b != nullptr) {
            const V4 bias = load4(b + o0 + 4 * j);
            acc0[j] = acc0[j] + bias;
            acc1[j] = acc1[j] + bias;
          }
          __builtin_memcpy(y + r * out + o0 + 4 * j, &acc0[j], sizeof(V4));
          if (pair) __builtin_memcpy(y + (r + 1) * out + o0 + 4 * j, &acc1[j], sizeof(V4));
        }
      }
    }
    return;
  }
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
    for (int i = 0; i < len; ++i) softmax_row(scores + (h * len + i) * len, len);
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

// Reference: for co, r, c: the 1x3 sum over (ci, kc), the 3x1 sum over (ci, kr). Here, for the
// 4-channel interaction-mask images: per row, blocks of 16 columns, one output channel at a time,
// so each broadcast weight feeds four vector sums. Each block's input columns are first copied into
// zero-bordered strips (a column outside the image reads 0), so the horizontal border taps add
// +-0 like the TCN's (see conv3x3_prelu_rows16). Columns past the last multiple of 4 take the
// reference's per-position path.
namespace {

// Output row r, columns [c0, c0 + 4 kVec), every output channel: the sums in the reference's
// order, then prelu((c13 + b) + c31) + x lane by lane.
template <int kVec>
inline void asymmetric_conv_block(const float* __restrict x, int height, int width, int r, int c0,
                                  const float* __restrict w31, const float* __restrict w13,
                                  const float* __restrict b13, float slope, float* __restrict y) {
  constexpr int kC = 4;
  constexpr int kCols = 4 * kVec;
  const int plane = height * width;
  float strip[kC][kCols + 2];  // columns c0 - 1 .. c0 + kCols of row r
  for (int ci = 0; ci < kC; ++ci) {
    const float* row = x + ci * plane + r * width;
    strip[ci][0] = c0 > 0 ? row[c0 - 1] : 0.0f;
    __builtin_memcpy(&strip[ci][1], row + c0, kCols * sizeof(float));
    strip[ci][kCols + 1] = c0 + kCols < width ? row[c0 + kCols] : 0.0f;
  }
  const V4 zero = {}, slope4 = splat4(slope);
  for (int co = 0; co < kC; ++co) {
    V4 h[kVec] = {}, v[kVec] = {};
    for (int ci = 0; ci < kC; ++ci) {
      for (int kc = 0; kc < 3; ++kc) {
        const V4 s = splat4(w13[(co * kC + ci) * 3 + kc]);
        for (int j = 0; j < kVec; ++j) h[j] = h[j] + s * load4(&strip[ci][kc + 4 * j]);
      }
    }
    for (int ci = 0; ci < kC; ++ci) {
      for (int kr = 0; kr < 3; ++kr) {
        const int rr = r + kr - 1;
        if (rr < 0 || rr >= height) continue;
        const V4 s = splat4(w31[(co * kC + ci) * 3 + kr]);
        const float* row = x + ci * plane + rr * width + c0;
        for (int j = 0; j < kVec; ++j) v[j] = v[j] + s * load4(row + 4 * j);
      }
    }
    const V4 bias = splat4(b13[co]);
    const float* own = x + co * plane + r * width + c0;
    float* out = y + co * plane + r * width + c0;
    for (int j = 0; j < kVec; ++j) {
      const V4 sum = (h[j] + bias) + v[j];
      const V4 activated = select4(sum > zero, sum, slope4 * sum) + load4(own + 4 * j);
      __builtin_memcpy(out + 4 * j, &activated, sizeof activated);
    }
  }
}

}  // namespace

void asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y) {
  constexpr int kC = 4;
  constexpr int kBlockVec = 4;  // h and v of four vectors: 8 accumulators
  if (channels != kC) {
    ref::asymmetric_conv(x, channels, height, width, w31, w13, b13, slope, y);  // any channel count
    return;
  }
  const int plane = height * width;
  const int vector_end = width / 4 * 4;
  for (int r = 0; r < height; ++r) {
    int c0 = 0;
    for (; c0 + 4 * kBlockVec <= vector_end; c0 += 4 * kBlockVec) {
      asymmetric_conv_block<kBlockVec>(x, height, width, r, c0, w31, w13, b13, slope, y);
    }
    for (; c0 < vector_end; c0 += 4) asymmetric_conv_block<1>(x, height, width, r, c0, w31, w13, b13, slope, y);
    for (int co = 0; co < kC; ++co) {
      for (int c = vector_end; c < width; ++c) {
        y[co * plane + r * width + c] = ref::asymmetric_conv_at(x, kC, height, width, w31, w13, b13, slope, co, r, c);
      }
    }
  }
}

// The exponential kernels below run the reference's element-wise steps as separate passes so the
// exponentials go through det::exp_n (four lanes at a time); each sum still runs over j ascending.
void softmax_row(float* x, int len) {
  float m = x[0];
  for (int j = 1; j < len; ++j) m = x[j] > m ? x[j] : m;
  for (int j = 0; j < len; ++j) x[j] = x[j] - m;
  det::exp_n(x, x, len);
  float s = 0.0f;
  for (int j = 0; j < len; ++j) s += x[j];
  for (int j = 0; j < len; ++j) x[j] = x[j] / s;
}

void sigmoid(float* v, int count) {
  for (int i = 0; i < count; ++i) v[i] = -v[i];
  det::exp_n(v, v, count);
  for (int i = 0; i < count; ++i) v[i] = 1.0f / (1.0f + v[i]);
}

void zero_softmax(const float* a, const float* m, int rows, int len, float* z) {
  for (int r = 0; r < rows; ++r) {
    float* zr = z + r * len;
    for (int j = 0; j < len; ++j) zr[j] = a[r * len + j] * m[r * len + j];  // z may be a: same index
    det::exp_n(zr, zr, len);
    float s = 0.0f;
    for (int j = 0; j < len; ++j) {
      const float t = zr[j] - 1.0f;
      zr[j] = t * t;
      s += zr[j];
    }
    const float denominator = s + 1e-5f;
    for (int j = 0; j < len; ++j) zr[j] = zr[j] / denominator;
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
  if (width == 16 && in_channels * height <= kMaxPaddedRows) {
    conv3x3_prelu_rows16(x, in_channels, height, w, b, out_channels, slope, residual, y);
  } else {
    conv3x3_prelu_any(x, in_channels, height, width, w, b, out_channels, slope, residual, y);
  }
}

}  // namespace trajmicro::kernels::fast

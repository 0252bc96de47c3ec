// Scalar reference kernels: plain loops in exactly the order reference.hpp states.
#include "trajmicro/kernels/reference.hpp"

#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::ref {

void linear(const float* x, int rows, int in, int x_row_stride, const float* w, const float* b, int out, float* y) {
  for (int r = 0; r < rows; ++r) {
    for (int o = 0; o < out; ++o) {
      float acc = 0.0f;
      for (int k = 0; k < in; ++k) acc += x[r * x_row_stride + k] * w[o * in + k];
      y[r * out + o] = b != nullptr ? acc + b[o] : acc;
    }
  }
}

void linear_prelu(const float* x, int rows, int in, const float* w, const float* b, int out, float slope, float* y) {
  linear(x, rows, in, in, w, b, out, y);
  for (int i = 0; i < rows * out; ++i) y[i] = prelu(y[i], slope);
}

void softmax_row(float* x, int len) {
  float m = x[0];
  for (int j = 1; j < len; ++j) m = x[j] > m ? x[j] : m;
  float s = 0.0f;
  for (int j = 0; j < len; ++j) {
    x[j] = det::exp(x[j] - m);
    s += x[j];
  }
  for (int j = 0; j < len; ++j) x[j] = x[j] / s;
}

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

void conv1x1(const float* x, int in_channels, int x_channel_stride, int plane, const float* w, const float* b,
             int out_channels, int y_channel_stride, float* y) {
  for (int co = 0; co < out_channels; ++co) {
    for (int p = 0; p < plane; ++p) {
      float acc = 0.0f;
      for (int ci = 0; ci < in_channels; ++ci) acc += w[co * in_channels + ci] * x[ci * x_channel_stride + p];
      y[co * y_channel_stride + p] = b != nullptr ? acc + b[co] : acc;
    }
  }
}

void fusion_channel(const float* x, int channels, int x_channel_stride, int plane, const float* w, const float* b,
                    float slope, int c, float* y) {
  conv1x1(x, channels, x_channel_stride, plane, w + c * channels, b + c, 1, plane, y);
  for (int p = 0; p < plane; ++p) y[p] = prelu(y[p], slope) + x[c * x_channel_stride + p];
}

void fusion(const float* x, int channels, int x_channel_stride, int plane, const float* w, const float* b, float slope,
            int y_channel_stride, float* y) {
  for (int c = 0; c < channels; ++c)
    fusion_channel(x, channels, x_channel_stride, plane, w, b, slope, c, y + c * y_channel_stride);
}

float asymmetric_conv_at(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                         const float* b13, float slope, int co, int r, int c) {
  const int plane = height * width;
  float c13 = 0.0f;
  for (int ci = 0; ci < channels; ++ci) {
    for (int kc = 0; kc < 3; ++kc) {
      const int cc = c + kc - 1;
      if (cc >= 0 && cc < width) c13 += w13[(co * channels + ci) * 3 + kc] * x[ci * plane + r * width + cc];
    }
  }
  c13 = c13 + b13[co];
  float c31 = 0.0f;
  for (int ci = 0; ci < channels; ++ci) {
    for (int kr = 0; kr < 3; ++kr) {
      const int rr = r + kr - 1;
      if (rr >= 0 && rr < height) c31 += w31[(co * channels + ci) * 3 + kr] * x[ci * plane + rr * width + c];
    }
  }
  return prelu(c13 + c31, slope) + x[co * plane + r * width + c];
}

void asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y) {
  for (int co = 0; co < channels; ++co) {
    for (int r = 0; r < height; ++r) {
      for (int c = 0; c < width; ++c) {
        y[(co * height + r) * width + c] =
            asymmetric_conv_at(x, channels, height, width, w31, w13, b13, slope, co, r, c);
      }
    }
  }
}

void copy_rows(const float* x, int rows, int cols, int x_row_stride, float* y, int y_row_stride) {
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) y[r * y_row_stride + c] = x[r * x_row_stride + c];
  }
}

void add(float* y, const float* x, int count) {
  for (int i = 0; i < count; ++i) y[i] = y[i] + x[i];
}

void axpy(float* y, float a, const float* x, int count) {
  for (int i = 0; i < count; ++i) y[i] = y[i] + a * x[i];
}

void zero(float* y, int count) {
  for (int i = 0; i < count; ++i) y[i] = 0.0f;
}

void sigmoid(float* v, int count) {
  for (int i = 0; i < count; ++i) v[i] = det::sigmoid(v[i]);
}

namespace {
void add_identity(float* m, int heads, int rows, int cols) {
  for (int h = 0; h < heads; ++h) {
    for (int i = 0; i < rows && i < cols; ++i) m[(h * rows + i) * cols + i] += 1.0f;
  }
}
}  // namespace

void mask_fixed(float* m, int heads, int rows, int cols) {
  for (int i = 0; i < heads * rows * cols; ++i) m[i] = m[i] > 0.5f ? m[i] : 0.0f;
  add_identity(m, heads, rows, cols);
}

void mask_adaptive(float* m, int heads, int rows, int cols) {
  const int map = rows * cols;
  for (int p = 0; p < map; ++p) {
    float sum = m[p];
    for (int h = 1; h < heads; ++h) sum += m[h * map + p];
    const float threshold = sum / static_cast<float>(heads);
    for (int h = 0; h < heads; ++h) {
      float& v = m[h * map + p];
      v = v > threshold ? v : 0.0f;
    }
  }
  add_identity(m, heads, rows, cols);
}

void zero_softmax(const float* a, const float* m, int rows, int len, float* z) {
  for (int r = 0; r < rows; ++r) {
    float s = 0.0f;
    for (int j = 0; j < len; ++j) {
      const float t = det::exp(a[r * len + j] * m[r * len + j]) - 1.0f;
      z[r * len + j] = t * t;
      s += z[r * len + j];
    }
    const float denominator = s + 1e-5f;
    for (int j = 0; j < len; ++j) z[r * len + j] = z[r * len + j] / denominator;
  }
}

void aggregate(const float* z, int rows, int len, const float* x, int x_row_stride, int features, float* y) {
  for (int i = 0; i < rows; ++i) {
    for (int f = 0; f < features; ++f) {
      float acc = 0.0f;
      for (int j = 0; j < len; ++j) acc += z[i * len + j] * x[j * x_row_stride + f];
      y[i * features + f] = acc;
    }
  }
}

void conv3x3_prelu(const float* x, int in_channels, int height, int width, const float* w, const float* b,
                   int out_channels, float slope, bool residual, float* y) {
  const int plane = height * width;
  for (int co = 0; co < out_channels; ++co) {
    for (int r = 0; r < height; ++r) {
      for (int c = 0; c < width; ++c) {
        float acc = 0.0f;
        for (int ci = 0; ci < in_channels; ++ci) {
          for (int kr = 0; kr < 3; ++kr) {
            const int rr = r + kr - 1;
            if (rr < 0 || rr >= height) continue;
            for (int kc = 0; kc < 3; ++kc) {
              const int cc = c + kc - 1;
              if (cc >= 0 && cc < width)
                acc += w[((co * in_channels + ci) * 3 + kr) * 3 + kc] * x[ci * plane + rr * width + cc];
            }
          }
        }
        const int at = co * plane + r * width + c;
        const float v = prelu(acc + b[co], slope);
        y[at] = residual ? v + x[at] : v;
      }
    }
  }
}

void mean_of(const float* v, int count, int stride, int len, float* y) {
  for (int l = 0; l < len; ++l) {
    float sum = v[l];
    for (int k = 1; k < count; ++k) sum += v[k * stride + l];
    y[l] = sum / static_cast<float>(count);
  }
}

}  // namespace trajmicro::kernels::ref

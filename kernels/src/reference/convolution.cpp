// Reference convolutions: plain loops in exactly the order reference.hpp states.
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::kernels::ref {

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

}  // namespace trajmicro::kernels::ref

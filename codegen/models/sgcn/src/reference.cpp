// The SGCN-family forward pass, step by step as docs/models.md numbers it, from reference kernels only.
#include "trajmicro/models/sgcn/reference.hpp"

#include <algorithm>

#include "trajmicro/kernels/reference.hpp"
#include "trajmicro/prediction.hpp"

namespace trajmicro::host {
namespace {

namespace ref = trajmicro::kernels::ref;
using Buffer = std::vector<float>;

constexpr int kT = kObsLen;
constexpr int kP = kPredLen;
constexpr int kH = kSgcnHeads;
constexpr int kW = kSgcnWidth;
constexpr int kG = kSgcnGcnWidth;

Buffer zeros(int count) { return Buffer(static_cast<std::size_t>(count), 0.0f); }

// Attention scores over `len` items whose features are rows of `x` (row stride `stride`):
// e = motion_embed(x[0..motion)) [+ class_embed(x[motion..motion+6))], Q = query(e), K = key(e),
// scores (4, len, len) = softmax(Q_h K_h^T / 8).
Buffer attention(const SgcnWeights& w, const std::string& branch, const float* x, int len, int stride, int motion) {
  Buffer e = zeros(len * kW);
  ref::linear(x, len, motion, stride, w.data(branch + ".motion_embed.weight"), w.data(branch + ".motion_embed.bias"),
              kW, e.data());
  if (w.class_features) {
    Buffer class_e = zeros(len * kW);
    ref::linear(x + motion, len, kNumAgentClasses, stride, w.data(branch + ".class_embed.weight"),
                w.data(branch + ".class_embed.bias"), kW, class_e.data());
    ref::add(e.data(), class_e.data(), len * kW);
  }
  Buffer q = zeros(len * kW), k = zeros(len * kW), scores = zeros(kH * len * len);
  ref::linear(e.data(), len, kW, kW, w.data(branch + ".query.weight"), w.data(branch + ".query.bias"), kW, q.data());
  ref::linear(e.data(), len, kW, kW, w.data(branch + ".key.weight"), w.data(branch + ".key.bias"), kW, k.data());
  ref::attention_scores(q.data(), k.data(), len, kH, kW / kH, 8.0f, scores.data());  // scale sqrt(model width)
  return scores;
}

// Seven asymmetric-convolution layers on `images` images of (4, side, side), then sigmoid.
Buffer interaction_mask(const SgcnWeights& w, const std::string& stack, const Buffer& x, int images, int side,
                        Buffer* logits) {
  const int image = kH * side * side;
  Buffer a = x, b = zeros(images * image);
  for (int l = 0; l < kSgcnMaskLayers; ++l) {
    const std::string p = stack + "." + std::to_string(l);
    for (int m = 0; m < images; ++m) {
      ref::asymmetric_conv(a.data() + m * image, kH, side, side, w.data(p + ".conv3x1.weight"),
                           w.data(p + ".conv1x3.weight"), w.data(p + ".conv1x3.bias"), w.scalar(p + ".prelu.weight"),
                           b.data() + m * image);
    }
    std::swap(a, b);
  }
  if (logits != nullptr) *logits = a;
  ref::sigmoid(a.data(), images * image);
  return a;
}

}  // namespace

std::vector<float> SgcnReference::forward(const std::vector<float>& v, int n, SgcnTrace* trace) const {
  SgcnTrace local;
  SgcnTrace& t = trace != nullptr ? *trace : local;
  attention_stage(v, n, t);
  fusion_stage(t, n, t);
  mask_stage(t, n, t);
  adjacency_stage(t, n, t);
  gcn_stage(v, t, n, t);
  tcn_stage(t, n, t);
  head_stage(t, n, t);
  return t.at("output");
}

// 1-2. Attention: spatial per step over agents on (dx, dy[, L]); temporal per agent over steps on
// (t + 1, dx, dy[, L]).
void SgcnReference::attention_stage(const std::vector<float>& v, int n, SgcnTrace& out) const {
  const int f = input_features();
  Buffer a_s = zeros(kT * kH * n * n), a_t = zeros(n * kH * kT * kT);
  for (int t = 0; t < kT; ++t) {
    const Buffer s = attention(w_, "spatial_attn", v.data() + t * n * f + 1, n, f, 2);
    std::copy(s.begin(), s.end(), a_s.begin() + t * kH * n * n);
  }
  for (int i = 0; i < n; ++i) {
    const Buffer s = attention(w_, "temporal_attn", v.data() + i * f, kT, n * f, 3);
    std::copy(s.begin(), s.end(), a_t.begin() + i * kH * kT * kT);
  }
  out["attention_spatial"] = std::move(a_s);
  out["attention_temporal"] = std::move(a_t);
}

// 3. Fusion: per head, the T maps are the channels of a 1x1 convolution.
void SgcnReference::fusion_stage(const SgcnTrace& in, int n, SgcnTrace& out) const {
  const Buffer& a_s = in.at("attention_spatial");
  Buffer f_s = zeros(kT * kH * n * n);
  for (int h = 0; h < kH; ++h) {
    ref::fusion(a_s.data() + h * n * n, kT, kH * n * n, n * n, w_.data("fusion_conv.weight"),
                w_.data("fusion_conv.bias"), w_.scalar("fusion_prelu.weight"), kH * n * n, f_s.data() + h * n * n);
  }
  out["fused_spatial"] = std::move(f_s);
}

// 4-5. Interaction masks: 7 asymmetric convolutions, sigmoid, threshold, + identity.
void SgcnReference::mask_stage(const SgcnTrace& in, int n, SgcnTrace& out) const {
  Buffer logits_s, logits_t;
  Buffer m_s = interaction_mask(w_, "spatial_mask_layers", in.at("fused_spatial"), kT, n, &logits_s);
  Buffer m_t = interaction_mask(w_, "temporal_mask_layers", in.at("attention_temporal"), n, kT, &logits_t);
  for (int t = 0; t < kT; ++t) {
    float* m = m_s.data() + t * kH * n * n;
    w_.mask == MaskKind::kFixed ? ref::mask_fixed(m, kH, n, n) : ref::mask_adaptive(m, kH, n, n);
  }
  for (int i = 0; i < n; ++i) {
    float* m = m_t.data() + i * kH * kT * kT;
    w_.mask == MaskKind::kFixed ? ref::mask_fixed(m, kH, kT, kT) : ref::mask_adaptive(m, kH, kT, kT);
  }
  out["mask_logits_spatial"] = std::move(logits_s);
  out["mask_logits_temporal"] = std::move(logits_t);
  out["mask_spatial"] = std::move(m_s);
  out["mask_temporal"] = std::move(m_t);
}

// 6. Sparse adjacencies Z = ZeroSoftmax(A * M) of the dense attention maps.
void SgcnReference::adjacency_stage(const SgcnTrace& in, int n, SgcnTrace& out) const {
  Buffer z_s = zeros(kT * kH * n * n), z_t = zeros(n * kH * kT * kT);
  ref::zero_softmax(in.at("attention_spatial").data(), in.at("mask_spatial").data(), kT * kH * n, n, z_s.data());
  ref::zero_softmax(in.at("attention_temporal").data(), in.at("mask_temporal").data(), n * kH * kT, kT, z_t.data());
  out["adjacency_spatial"] = std::move(z_s);
  out["adjacency_temporal"] = std::move(z_t);
}

// 7. Two graph-convolution branches. ST: spatial (per step and head) then temporal (per agent and
// head); TS: temporal then spatial. Every result is stored (N, 4, T, 16). Then
// H = head_mix(ST) + TS, per agent over the 4 heads (channels of T x 16 images).
void SgcnReference::gcn_stage(const std::vector<float>& v, const SgcnTrace& in, int n, SgcnTrace& out) const {
  const SgcnWeights& w = w_;
  const int f = input_features();
  const int xf = f - 1;  // graph-convolution input: (dx, dy[, one-hot])
  const Buffer& z_s = in.at("adjacency_spatial");
  const Buffer& z_t = in.at("adjacency_temporal");
  Buffer agg = zeros(std::max(n, kT) * kG), rows = zeros(std::max(n, kT) * kG);
  Buffer st_spatial = zeros(kT * kH * n * kG);  // (T, 4, N, 16)
  Buffer st = zeros(n * kH * kT * kG), ts_temporal = zeros(n * kH * kT * kG), ts = zeros(n * kH * kT * kG);
  for (int t = 0; t < kT; ++t) {
    for (int h = 0; h < kH; ++h) {
      ref::aggregate(z_s.data() + (t * kH + h) * n * n, n, n, v.data() + t * n * f + 1, f, xf, agg.data());
      ref::linear_prelu(agg.data(), n, xf, w.data("gcn_st_spatial.linear.weight"), nullptr, kG,
                        w.scalar("gcn_st_spatial.prelu.weight"), st_spatial.data() + (t * kH + h) * n * kG);
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int h = 0; h < kH; ++h) {
      const float* z = z_t.data() + (i * kH + h) * kT * kT;
      ref::aggregate(z, kT, kT, st_spatial.data() + (h * n + i) * kG, kH * n * kG, kG, agg.data());
      ref::linear_prelu(agg.data(), kT, kG, w.data("gcn_st_temporal.linear.weight"), nullptr, kG,
                        w.scalar("gcn_st_temporal.prelu.weight"), st.data() + (i * kH + h) * kT * kG);
      ref::aggregate(z, kT, kT, v.data() + i * f + 1, n * f, xf, agg.data());
      ref::linear_prelu(agg.data(), kT, xf, w.data("gcn_ts_temporal.linear.weight"), nullptr, kG,
                        w.scalar("gcn_ts_temporal.prelu.weight"), ts_temporal.data() + (i * kH + h) * kT * kG);
    }
  }
  for (int t = 0; t < kT; ++t) {
    for (int h = 0; h < kH; ++h) {
      ref::aggregate(z_s.data() + (t * kH + h) * n * n, n, n, ts_temporal.data() + (h * kT + t) * kG, kH * kT * kG, kG,
                     agg.data());
      ref::linear_prelu(agg.data(), n, kG, w.data("gcn_ts_spatial.linear.weight"), nullptr, kG,
                        w.scalar("gcn_ts_spatial.prelu.weight"), rows.data());
      for (int i = 0; i < n; ++i) {
        std::copy_n(rows.begin() + i * kG, kG, ts.begin() + ((i * kH + h) * kT + t) * kG);
      }
    }
  }
  Buffer hidden = zeros(n * kH * kT * kG);
  for (int i = 0; i < n; ++i) {
    const int at = i * kH * kT * kG;
    ref::conv1x1(st.data() + at, kH, kT * kG, kT * kG, w.data("head_mix.weight"), nullptr, kH, kT * kG,
                 hidden.data() + at);
    ref::add(hidden.data() + at, ts.data() + at, kH * kT * kG);
  }
  out["gcn_spatial_temporal"] = std::move(st);
  out["gcn_temporal_spatial"] = std::move(ts);
  out["gcn_fused"] = std::move(hidden);
}

// 8. TCN per agent on (T channels, 4 x 16 images): the hidden state transposed to (T, 4, 16).
void SgcnReference::tcn_stage(const SgcnTrace& in, int n, SgcnTrace& out) const {
  const SgcnWeights& w = w_;
  const Buffer& hidden = in.at("gcn_fused");
  Buffer image = zeros(kT * kH * kG), x = zeros(kP * kH * kG), y = zeros(kP * kH * kG);
  Buffer tcn = zeros(n * kP * kH * kG);
  for (int i = 0; i < n; ++i) {
    for (int h = 0; h < kH; ++h) {
      for (int t = 0; t < kT; ++t) {
        std::copy_n(hidden.begin() + ((i * kH + h) * kT + t) * kG, kG, image.begin() + (t * kH + h) * kG);
      }
    }
    ref::conv3x3_prelu(image.data(), kT, kH, kG, w.data("tcn.0.conv.weight"), w.data("tcn.0.conv.bias"), kP,
                       w.scalar("tcn.0.prelu.weight"), false, x.data());
    for (int l = 1; l < kSgcnTcnLayers; ++l) {
      const std::string p = "tcn." + std::to_string(l);
      ref::conv3x3_prelu(x.data(), kP, kH, kG, w.data(p + ".conv.weight"), w.data(p + ".conv.bias"), kP,
                         w.scalar(p + ".prelu.weight"), true, y.data());
      std::swap(x, y);
    }
    std::copy(x.begin(), x.end(), tcn.begin() + i * kP * kH * kG);
  }
  out["tcn_output"] = std::move(tcn);
}

// 9. Output head per (agent, step, head), then the mean over the heads.
void SgcnReference::head_stage(const SgcnTrace& in, int n, SgcnTrace& out) const {
  const Buffer& tcn = in.at("tcn_output");
  constexpr int kO = kStepGaussianFloats;
  Buffer per_head = zeros(n * kP * kH * kO);
  ref::linear(tcn.data(), n * kP * kH, kG, kG, w_.data("output.weight"), w_.data("output.bias"), kO, per_head.data());
  Buffer result = zeros(kP * n * kO);
  for (int i = 0; i < n; ++i) {
    for (int p = 0; p < kP; ++p) {
      ref::mean_of(per_head.data() + (i * kP + p) * kH * kO, kH, kO, kO, result.data() + (p * n + i) * kO);
    }
  }
  out["head_per_head"] = std::move(per_head);
  out["output"] = std::move(result);
}

}  // namespace trajmicro::host

// UniEdge's node inputs of a validated scene (docs/models.md "UniEdge", steps 1-3), firmware-safe:
// no heap, no libm (det::acos).
//   uniedge_motion: per agent and observed step, u = v - g (v the displacement, zero at step 0;
//     g the agent's goal displacement, never added back), |u| and the angle between u and the
//     previous step's u (the first step's previous being itself);
//   uniedge_patch_nodes: the node features [Lin(1->32)(|u|) | Lin(1->32)(angle) | Lin(2->64)(u)] of
//     one patch's steps, node (agent i, step s) in row i * patch_len + s;
//   uniedge_placeholder: the per-forward standard-normal placeholder of one agent (⚑: the released
//     code draws it afresh at every forward), from the counter-based generator.
//   uniedge_inputs / uniedge_conditioned_placeholder: the generated forward's input builders (a
//     validated scene and its ForwardConditions into arena rows).
// Every operation is the released PyTorch code's, in its order (float32, no fused multiply-add).
#pragma once

#include <cstdint>

#include "trajmicro/conditions.hpp"
#include "trajmicro/kernels/det_math.hpp"
#include "trajmicro/sampling.hpp"
#include "trajmicro/scene.hpp"

namespace trajmicro {

inline constexpr int kUniEdgeMotionFloats = 4;  // |u|, angle, ux, uy
inline constexpr int kUniEdgeWidth = 128;
inline constexpr float kUniEdgeAngleEps = 1e-6f;

template <class N>
constexpr N uniedge_motion_flops(N agents) {
  // 2 differences, 2 goal subtractions, |u| (3 and a root), the cosine (2 + 2 + 2 + 1), acos.
  return agents * kObsLen * 16;
}

// xy: point (agent i, step t) at xy[2 * (i * point_stride + t)]; goals: 2 per agent; motion:
// (agents, kObsLen, kUniEdgeMotionFloats).
inline void uniedge_motion(const float* xy, int agents, int point_stride, const float* goals, float* motion) {
  for (int i = 0; i < agents; ++i) {
    const float* p = xy + 2 * i * point_stride;
    float prev_x = 0.0f, prev_y = 0.0f, prev_norm = 0.0f;
    for (int t = 0; t < kObsLen; ++t) {
      const float vx = t > 0 ? p[2 * t] - p[2 * (t - 1)] : 0.0f;
      const float vy = t > 0 ? p[2 * t + 1] - p[2 * (t - 1) + 1] : 0.0f;
      const float ux = vx - goals[2 * i];
      const float uy = vy - goals[2 * i + 1];
      const float norm = __builtin_sqrtf(ux * ux + uy * uy);
      if (t == 0) {
        prev_x = ux;
        prev_y = uy;
        prev_norm = norm;
      }
      float cosine = (prev_x * ux + prev_y * uy) / ((prev_norm + kUniEdgeAngleEps) * (norm + kUniEdgeAngleEps));
      cosine = cosine < -1.0f ? -1.0f : (cosine > 1.0f ? 1.0f : cosine);
      float* m = motion + (i * kObsLen + t) * kUniEdgeMotionFloats;
      m[0] = norm;
      m[1] = det::acos(cosine);
      m[2] = ux;
      m[3] = uy;
      prev_x = ux;
      prev_y = uy;
      prev_norm = norm;
    }
  }
}

template <class N>
constexpr N uniedge_patch_nodes_flops(N agents, N patch_len) {
  return agents * patch_len * (32 * 2 + 32 * 2 + 64 * 5);
}

// x: (agents * patch_len, 128). Weights as stored: w_speed, w_angle (32 x 1), w_vel (64 x 2).
inline void uniedge_patch_nodes(const float* motion, int agents, int first_step, int patch_len, const float* w_speed,
                                const float* b_speed, const float* w_angle, const float* b_angle, const float* w_vel,
                                const float* b_vel, float* x) {
  for (int i = 0; i < agents; ++i) {
    for (int s = 0; s < patch_len; ++s) {
      const float* m = motion + (i * kObsLen + first_step + s) * kUniEdgeMotionFloats;
      float* row = x + (i * patch_len + s) * kUniEdgeWidth;
      for (int o = 0; o < 32; ++o) row[o] = (0.0f + m[0] * w_speed[o]) + b_speed[o];
      for (int o = 0; o < 32; ++o) row[32 + o] = (0.0f + m[1] * w_angle[o]) + b_angle[o];
      for (int o = 0; o < 64; ++o) row[64 + o] = ((0.0f + m[2] * w_vel[2 * o]) + m[3] * w_vel[2 * o + 1]) + b_vel[o];
    }
  }
}

// The placeholder's counters carry this tag in their step word; sample draws use steps 0..11, so the
// two never share a block (training/trajmicro_train/philox.py draws the same numbers in numpy).
inline constexpr std::uint32_t kUniEdgePlaceholderTag = 0x80000000u;

// out[2 j], out[2 j + 1] = the Box-Muller pair of the Philox block keyed by (seed; window, agent,
// tag | forward, j), j < 64: the placeholder of forward number `forward` (a hypothesis) of a scene.
inline void uniedge_placeholder(std::uint64_t seed, std::uint32_t window, std::uint32_t agent, std::uint32_t forward,
                                float* out) {
  for (std::uint32_t j = 0; j < kUniEdgeWidth / 2; ++j) {
    const Philox4x32Block block = draw_block(seed, SampleCounter{window, agent, kUniEdgePlaceholderTag | forward, j});
    standard_normal_pair(block, &out[2 * j], &out[2 * j + 1]);
  }
}

template <class N>
constexpr N uniedge_inputs_flops(N) {
  return N(0);
}

// xy: the live agents' observed positions (agents, kObsLen, 2); goals: their goals (agents, 2).
template <int MaxAgents>
void uniedge_inputs(const Scene<MaxAgents>& scene, const ForwardConditions<MaxAgents>& conditions, float* xy,
                    float* goals) {
  const int agents = scene.live_agents();
  for (int i = 0; i < agents; ++i) {
    for (int t = 0; t < kObsLen; ++t) {
      xy[2 * (i * kObsLen + t)] = scene.positions[i][t].x;
      xy[2 * (i * kObsLen + t) + 1] = scene.positions[i][t].y;
    }
    goals[2 * i] = conditions.goals[i].x;
    goals[2 * i + 1] = conditions.goals[i].y;
  }
}

// Agent `agent`'s placeholder (kUniEdgeWidth floats) for this forward: uniedge_placeholder keyed by
// the conditions' seed, window and forward number.
template <int MaxAgents>
void uniedge_conditioned_placeholder(const ForwardConditions<MaxAgents>& conditions, int agent, float* out) {
  uniedge_placeholder(conditions.key.seed, conditions.key.window, static_cast<std::uint32_t>(agent), conditions.forward,
                      out);
}

}  // namespace trajmicro

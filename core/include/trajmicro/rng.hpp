// Counter-based random numbers: Philox4x32-10 (Salmon et al., "Parallel random numbers: as easy
// as 1, 2, 3", SC'11). A draw is a pure function of (key, counter), so a sample keyed by
// (seed, window, agent, step, sample) is the same whatever the evaluation order, thread count or
// machine: there is no stream state to share or to advance.
#pragma once

#include <cstdint>

namespace trajmicro {

struct Philox4x32Block {
  std::uint32_t v[4];
};

namespace detail {
inline void mulhilo32(std::uint32_t a, std::uint32_t b, std::uint32_t* hi, std::uint32_t* lo) {
  const std::uint64_t product = static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(b);
  *hi = static_cast<std::uint32_t>(product >> 32);
  *lo = static_cast<std::uint32_t>(product);
}
}  // namespace detail

// Philox4x32 with 10 rounds; constants from the reference implementation (Random123).
inline Philox4x32Block philox4x32_10(Philox4x32Block counter, std::uint32_t key0, std::uint32_t key1) {
  constexpr std::uint32_t kMul0 = 0xD2511F53u;
  constexpr std::uint32_t kMul1 = 0xCD9E8D57u;
  constexpr std::uint32_t kWeyl0 = 0x9E3779B9u;
  constexpr std::uint32_t kWeyl1 = 0xBB67AE85u;
  Philox4x32Block c = counter;
  for (int round = 0; round < 10; ++round) {
    std::uint32_t hi0, lo0, hi1, lo1;
    detail::mulhilo32(kMul0, c.v[0], &hi0, &lo0);
    detail::mulhilo32(kMul1, c.v[2], &hi1, &lo1);
    c = Philox4x32Block{{hi1 ^ c.v[1] ^ key0, lo1, hi0 ^ c.v[3] ^ key1, lo0}};
    key0 += kWeyl0;
    key1 += kWeyl1;
  }
  return c;
}

// The 24 high bits of a draw as a float in [0, 1) (exact: 24 bits fit the significand).
inline float uniform_co(std::uint32_t bits) { return static_cast<float>(bits >> 8) * 5.9604644775390625e-08f; }
// ... and in (0, 1], for logarithms.
inline float uniform_oc(std::uint32_t bits) { return static_cast<float>((bits >> 8) + 1u) * 5.9604644775390625e-08f; }

// Key of one sample draw. The seed is the key; the rest is the counter.
struct SampleCounter {
  std::uint32_t window;
  std::uint32_t agent;
  std::uint32_t step;
  std::uint32_t sample;
};

inline Philox4x32Block draw_block(std::uint64_t seed, SampleCounter c) {
  return philox4x32_10(Philox4x32Block{{c.window, c.agent, c.step, c.sample}}, static_cast<std::uint32_t>(seed),
                       static_cast<std::uint32_t>(seed >> 32));
}

}  // namespace trajmicro

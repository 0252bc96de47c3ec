// FNV-1a over exact float bits, shared by the target checks and the output digests (firmware-safe:
// no heap, no I/O).
#pragma once

#include <cstdint>
#include <cstring>

namespace trajmicro::test {

class Fnv1a {
 public:
  void add_u32(std::uint32_t v) {
    for (int byte = 0; byte < 4; ++byte) {
      hash_ ^= (v >> (8 * byte)) & 0xffu;
      hash_ *= 16777619u;
    }
  }
  // The float's bits; every NaN folds as the canonical quiet NaN 0x7fc00000.
  void add_float(float f) {
    std::uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    if ((b & 0x7f800000u) == 0x7f800000u && (b & 0x007fffffu) != 0u) b = 0x7fc00000u;
    add_u32(b);
  }
  std::uint32_t value() const { return hash_; }

 private:
  std::uint32_t hash_ = 2166136261u;
};

}  // namespace trajmicro::test

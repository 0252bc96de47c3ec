// Output digests of the generated models over a fixed scene set (model_checks.cpp). Firmware-safe.
// The models are the registry's with a committed target digest (cmake/models.cmake), one
// TRAJMICRO_TARGET_MODEL(<generated namespace>, "<registry id>", <digest>) line each in the
// target_models.inc that tests/target/CMakeLists.txt writes.
#pragma once

#include <cstdint>

namespace trajmicro::target {

// Misaligned calls to every model's C entry points (one value for all models; 0 if they differ).
std::uint32_t entry_guards_digest();

#define TRAJMICRO_TARGET_MODEL(ns, label, digest) std::uint32_t ns##_digest();
#include "target_models.inc"
#undef TRAJMICRO_TARGET_MODEL

}  // namespace trajmicro::target

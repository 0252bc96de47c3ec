// Output digests of the generated models over a fixed scene set (model_checks.cpp). Firmware-safe.
#pragma once

#include <cstdint>

namespace trajmicro::target {

// Our SGCN trained on ETH (weights/sgcn_eth.*), generated at MaxAgents 16.
std::uint32_t sgcn_eth_model_digest();
// Multiclass-SGCN from the authors' SDD checkpoint (../shared/checkpoints), MaxAgents 16.
std::uint32_t mcsgcn_official_model_digest();

}  // namespace trajmicro::target

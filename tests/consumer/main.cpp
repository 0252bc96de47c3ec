// Runs the generated model once on a 3-agent scene and checks the Status and the output bits: an
// FNV-1a digest that the in-tree build of the same weights gives too (MaxAgents changes capacity,
// never bits). Exit code 0 on success.
#include <cstdint>
#include <cstdio>

#include "../support/output_digest.hpp"
#include "../support/scene_builders.hpp"
#include "consumer_model.hpp"

int main() {
  using namespace trajmicro;
  namespace model = trajmicro::models::consumer_model;
  static model::Input scene{};
  static Prediction<model::kMaxAgents, 1> out{};
  static model::Workspace workspace;
  scene = test::make_linear_scene<model::kMaxAgents>(3);
  if (model::predict(scene, out, workspace) != Status::kOk) return 1;
  test::OutputDigest digest;
  digest.add(out.head, 3);
  constexpr std::uint32_t kExpected = EXPECTED_DIGEST;
  std::printf("consumer: forward ok, arena %zu bytes, output digest 0x%08x (expected 0x%08x)\n", model::kArenaBytes,
              digest.value(), kExpected);
  return digest.value() == kExpected ? 0 : 3;
}

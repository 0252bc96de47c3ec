// One generated model's footprint image (Cortex-M boards): a worst-case forward (n = MaxAgents,
// a pseudo-random scene) and 20 samples through the model's sample (a goal-conditioned model: 2,
// each one more forward, which adds no stack), then the measured stack high-water mark since reset.
// scripts/footprint.py reads flash and RAM from the linked image and this line from QEMU.
// TRAJMICRO_FOOTPRINT_MODEL names the generated model (its header and namespace).
#include <cstdio>

#include "../support/scene_builders.hpp"
#include "cortex-m-board.h"
#include "trajmicro/prediction.hpp"

#define TRAJMICRO_STRINGIFY_(x) #x
#define TRAJMICRO_STRINGIFY(x) TRAJMICRO_STRINGIFY_(x)
#include TRAJMICRO_STRINGIFY(TRAJMICRO_FOOTPRINT_MODEL.hpp)

namespace model = trajmicro::models::TRAJMICRO_FOOTPRINT_MODEL;
constexpr int kFootprintSamples = model::kConditioned ? 2 : 20;

// Global names so the footprint script finds them in the symbol table.
// Static, like a firmware's model state: the stack then holds only the model's own frames.
model::Workspace footprint_workspace;
trajmicro::Prediction<model::kMaxAgents, 20> footprint_prediction;
model::Input footprint_scene;

// Out of line, so the builder's temporary scene is not part of main's frame.
__attribute__((noinline)) void build_scene() {
  std::uint32_t state = 2026u;
  footprint_scene = trajmicro::test::make_pseudo_random_scene<model::kMaxAgents>(model::kMaxAgents, &state);
}

int main() {
  build_scene();
  // From here the mark counts startup + main's frame + the model's calls.
  trajmicro_stack_repaint();
  trajmicro::Status status = model::predict(footprint_scene, footprint_prediction, footprint_workspace);
  if (status == trajmicro::Status::kOk) {
    status = model::sample(footprint_scene, footprint_prediction, kFootprintSamples, {1u, 0u}, footprint_workspace);
  }
  // Read before printf, whose own frames are not the model's.
  const unsigned high_water = static_cast<unsigned>(trajmicro_stack_high_water_bytes());
  std::printf("status %s\nstack high-water %u bytes\n", trajmicro::status_name(status), high_water);
  return status == trajmicro::Status::kOk ? 0 : 1;
}

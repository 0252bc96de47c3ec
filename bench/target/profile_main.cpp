// The image scripts/target_profile.py traces (target.profile): one Multiclass-SGCN forward at
// n = 16 and one UniEdge predict at n = 2 (goal retrieval and forward) on the benchmarks'
// pseudo-random scenes, each between profile marks (profile_marks.hpp), their models compiled with
// op marks. Each segment is also counted with the board's instruction counter, so the profiler can
// check that its trace adds up to the same count. Lines for the profiler:
//   profile segment <label> counted <instructions>
//   profile op <label> <op> flops <FLOP>
#include <cstdint>
#include <cstdio>

#include "../../tests/support/scene_builders.hpp"
#include "instruction_counter.hpp"
#include "profile_marks.hpp"
#include "target_profile_mcsgcn_32.hpp"
#include "target_profile_uniedge_32.hpp"

namespace {

using namespace trajmicro;
namespace mcsgcn = models::target_profile_mcsgcn_32;
namespace uniedge = models::target_profile_uniedge_32;

constexpr int kCap = 32;
static_assert(mcsgcn::kMaxAgents == kCap && uniedge::kMaxAgents == kCap, "the scene and the models share a capacity");

Scene<kCap> g_scene;
Prediction<kCap, 20> g_prediction;
mcsgcn::Workspace g_mcsgcn_workspace;
uniedge::Workspace g_uniedge_workspace;

// Runs `body` as one segment; prints its label and its count. False if the body failed.
template <typename Body>
bool profile_segment(const char* label, Body body) {
  target::counter_start();
  const std::uint64_t begin = target::counter_ticks();
  target::profile_segment_begin();
  const Status status = body();
  target::profile_segment_end();
  const double counted = static_cast<double>(target::counter_ticks() - begin) * target::kInstructionsPerTick;
  std::printf("profile segment %s counted %.0f\n", label, counted);
  return status == Status::kOk;
}

template <typename OpFlops>
void print_op_flops(const char* label, int ops, int n, OpFlops op_flops) {
  for (int op = 0; op < ops; ++op) std::printf("profile op %s %d flops %.0f\n", label, op, op_flops(op, n));
}

}  // namespace

int main() {
  std::uint32_t state = 2026u;
  g_scene = test::make_pseudo_random_scene<kCap>(16, &state);
  if (!profile_segment("mcsgcn_forward_n16", [] { return mcsgcn::predict(g_scene, g_prediction, g_mcsgcn_workspace); }))
    return 2;
  print_op_flops("mcsgcn_forward_n16", mcsgcn::kOps, 16, [](int op, int n) { return mcsgcn::op_flops(op, n); });

  state = 2026u;
  g_scene = test::make_pseudo_random_scene<kCap>(2, &state);
  if (!profile_segment("uniedge_predict_n2",
                       [] { return uniedge::predict(g_scene, g_prediction, g_uniedge_workspace); }))
    return 2;
  print_op_flops("uniedge_predict_n2", uniedge::kOps, 2, [](int op, int n) { return uniedge::op_flops(op, n); });
  std::printf("done\n");
  return 0;
}

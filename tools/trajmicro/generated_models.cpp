#include "generated_models.hpp"

#include <algorithm>

// One #include per model built into the tool (written by CMakeLists.txt).
#include "eval_model_headers.inc"

namespace trajmicro::tool {
namespace {

// Runs a generated model on a host scene: copies it into the model's capacity (windows above it
// are rejected with kTooManyAgents, counted by the harness) and the head back out.
template <int MaxAgents, typename Workspace, typename Output,
          Status (*Forward)(const Scene<MaxAgents>&, Output&, Workspace&)>
class GeneratedPredictor final : public host::HostPredictor {
 public:
  GeneratedPredictor()
      : scene_(std::make_unique<Scene<MaxAgents>>()),
        workspace_(std::make_unique<Workspace>()),
        output_(std::make_unique<Output>()) {}

  Status predict(const host::HostScene& scene, host::HostPrediction& prediction) override {
    if (scene.num_agents > MaxAgents) return Status::kTooManyAgents;
    const int n = scene.live_agents();
    Scene<MaxAgents>& s = *scene_;
    s.num_agents = scene.num_agents;
    for (int i = 0; i < n; ++i) {
      std::copy(std::begin(scene.positions[i]), std::end(scene.positions[i]), std::begin(s.positions[i]));
      s.observed_mask[i] = scene.observed_mask[i];
      s.agent_ids[i] = scene.agent_ids[i];
      s.class_ids[i] = scene.class_ids[i];
    }
    const Status status = Forward(s, *output_, *workspace_);
    if (status != Status::kOk) return status;
    for (int p = 0; p < kPredLen; ++p) {
      for (int i = 0; i < n; ++i) prediction.head[p][i] = output_->head[p][i];
    }
    prediction.num_agents = scene.num_agents;
    prediction.num_samples = 0;
    return Status::kOk;
  }

 private:
  std::unique_ptr<Scene<MaxAgents>> scene_;
  std::unique_ptr<Workspace> workspace_;
  std::unique_ptr<Output> output_;
};

#define TRAJMICRO_GENERATED(ns, model_name, split_name, source_text)                                \
  GeneratedModel {                                                                                  \
    model_name, split_name, models::ns::kCoordinateDivisor, source_text, [] {                       \
      return std::unique_ptr<host::HostPredictor>(                                                  \
          new GeneratedPredictor<models::ns::kMaxAgents, models::ns::Workspace, models::ns::Output, \
                                 &models::ns::forward>());                                          \
    }                                                                                               \
  }

std::vector<GeneratedModel> build_list() {
  std::vector<GeneratedModel> list;
  // One entry per model built into the tool (written by CMakeLists.txt).
#include "eval_model_entries.inc"
  return list;
}

}  // namespace

const std::vector<GeneratedModel>& generated_models() {
  static const std::vector<GeneratedModel> list = build_list();
  return list;
}

}  // namespace trajmicro::tool

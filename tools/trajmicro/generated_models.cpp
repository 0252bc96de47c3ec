#include "generated_models.hpp"

#include <memory>

// One #include per model built into the tool (written by CMakeLists.txt).
#include "eval_model_headers.inc"

namespace trajmicro::tool {
namespace {

// A generated model as a firmware-style predictor for PredictorAdapter (the one adapter every
// model of the tool goes through). The tool generates every model at kHostMaxAgents, so the
// harness's scene and prediction are the model's own Input and Prediction: nothing is copied.
template <typename Workspace, Status (*Predict)(const host::HostScene&, host::HostPrediction&, Workspace&)>
class GeneratedPredictor {
 public:
  Status predict(const host::HostScene& scene, host::HostPrediction& prediction) const {
    return Predict(scene, prediction, *workspace_);
  }

 private:
  std::unique_ptr<Workspace> workspace_ = std::make_unique<Workspace>();  // the arena: megabytes at 128 agents
};

#define TRAJMICRO_GENERATED(ns, model_name, split_name, source_text)                                              \
  GeneratedModel {                                                                                                \
    model_name, split_name, models::ns::kModel, models::ns::kFamily, models::ns::kCoordinateDivisor, source_text, \
        models::ns::kProtocol, models::ns::kSampler, [] {                                                         \
          static_assert(models::ns::kMaxAgents == host::kHostMaxAgents, "the tool's models take host scenes");    \
          using Model = GeneratedPredictor<models::ns::Workspace, &models::ns::predict<host::kHostMaxSamples>>;   \
          return std::unique_ptr<host::HostPredictor>(new host::PredictorAdapter<Model>(Model()));                \
        }                                                                                                         \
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

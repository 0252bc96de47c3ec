#include "generated_models.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "trajmicro/models/uniedge/experts.hpp"
#include "trajmicro/released_sampler.hpp"

// One #include per model built into the tool (written by CMakeLists.txt).
#include "eval_model_headers.inc"

namespace trajmicro::tool {
namespace {

// A generated model as a firmware-style predictor for PredictorAdapter (the one adapter every
// model of the tool goes through). The tool generates every model at kHostMaxAgents, so the
// harness's scene and prediction are the model's own Input and Prediction: nothing is copied.
template <typename Workspace, Status (*Predict)(const host::HostScene&, host::HostPrediction&, Workspace&),
          Status (*Sample)(const host::HostScene&, host::HostPrediction&, int, SampleKey, Workspace&, Sampler)>
class GeneratedPredictor {
 public:
  explicit GeneratedPredictor(Sampler sampler) : sampler_(sampler) {}
  Status predict(const host::HostScene& scene, host::HostPrediction& prediction) const {
    *hypotheses_used_ = 1;  // a goal-conditioned predict runs the largest cluster's goal only
    return Predict(scene, prediction, *workspace_);
  }
  Status sample(const host::HostScene& scene, host::HostPrediction& prediction, int num_samples, SampleKey key) const {
    *hypotheses_used_ = num_samples;  // one hypothesis per sample
    return Sample(scene, prediction, num_samples, key, *workspace_, sampler_);
  }
  // A goal-conditioned model's workspace keeps the hypotheses its last call ran.
  int goals(int agents, std::vector<Point>& goals) const {
    if constexpr (requires { workspace_->hypotheses; }) {
      goals.clear();
      for (int h = 0; h < *hypotheses_used_; ++h) {
        for (int i = 0; i < agents; ++i) goals.push_back(workspace_->hypotheses[h][i]);
      }
      return *hypotheses_used_;
    } else {
      return 0;
    }
  }

 private:
  Sampler sampler_;
  std::shared_ptr<Workspace> workspace_ = std::make_shared<Workspace>();  // the arena: megabytes at 128 agents
  std::shared_ptr<int> hypotheses_used_ = std::make_shared<int>(0);
};

// The published protocol's expert tables of a training folder (every expert, the 20-step feature),
// built once per folder and shared.
// [[maybe_unused]]: a build whose tool has no goal-conditioned model (a cross build has none) never calls it.
[[maybe_unused]] std::shared_ptr<const host::GoalTables> published_tables(const std::filesystem::path& train_dir) {
  static std::mutex mutex;
  static std::map<std::filesystem::path, std::shared_ptr<const host::GoalTables>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& entry = cache[train_dir];
  if (!entry) {
    const auto experts = host::read_expert_set(train_dir);
    entry = std::make_shared<const host::GoalTables>(
        host::goal_tables(experts, host::database_experts(experts.size(), 0), host::GoalProtocol::kPublished));
  }
  return entry;
}

// A goal-conditioned model under the published protocol (for comparison with the paper only: it
// reads the true future). Each agent's goal is host::published_goal of its observed and true
// positions; one forward per window, its placeholder keyed (seed, window, 0), and K futures drawn
// from that one head by the sampler.
template <typename Workspace, typename Conditions, int Retrieved, int Centres,
          Status (*PredictGiven)(const host::HostScene&, const Conditions&, host::HostPrediction&, Workspace&)>
class PublishedPredictor {
 public:
  PublishedPredictor(std::shared_ptr<const host::GoalTables> tables, Sampler sampler)
      : tables_(std::move(tables)), sampler_(sampler) {}

  void see_truth(const host::HostTruth& truth) { *truth_ = truth; }
  // One goal per agent: the centre nearest its true final displacement.
  int goals(int agents, std::vector<Point>& goals) const {
    goals.assign(conditions_->goals, conditions_->goals + agents);
    return 1;
  }

  // The head of the forward keyed (0, 0, 0); sample() runs the keyed one.
  Status predict(const host::HostScene& scene, host::HostPrediction& prediction) const {
    const Status status = goals_of(scene);
    if (status != Status::kOk) return status;
    conditions_->key = SampleKey{0, 0};
    return PredictGiven(scene, *conditions_, prediction, *workspace_);
  }
  Status sample(const host::HostScene& scene, host::HostPrediction& prediction, int num_samples, SampleKey key) const {
    conditions_->key = key;
    Status status = PredictGiven(scene, *conditions_, prediction, *workspace_);
    if (status != Status::kOk || sampler_ == Sampler::kIid) {
      return status != Status::kOk ? status : sample_futures(scene, prediction, num_samples, key);
    }
    Point points[goals::kMaxCentres];
    status = released_sampler_points(key, num_samples, points, *scratch_);
    if (status != Status::kOk) return status;
    status = sample_futures_points(scene, prediction.head, prediction.num_agents, prediction.samples, 0, num_samples,
                                   points);
    if (status == Status::kOk) prediction.num_samples = num_samples;
    return status;
  }

 private:
  // Retrieval over the whole expert set is the slow part (one soft-DTW per expert and agent), and a
  // window's goals do not depend on the seed: they are kept per window, keyed by the bytes of its
  // observed and true positions.
  Status goals_of(const host::HostScene& scene) const {
    if (truth_->num_agents != scene.num_agents) return Status::kInvalidArgument;
    const int n = scene.live_agents();
    std::string key(reinterpret_cast<const char*>(scene.positions),
                    sizeof(Point) * kObsLen * static_cast<std::size_t>(n));
    key.append(reinterpret_cast<const char*>(truth_->future), sizeof(Point) * kPredLen * static_cast<std::size_t>(n));
    auto& known = (*known_goals_)[key];
    if (!known.empty()) {
      for (int i = 0; i < n; ++i) conditions_->goals[i] = known[static_cast<std::size_t>(i)];
      conditions_->forward = 0;
      return Status::kOk;
    }
    for (int i = 0; i < scene.live_agents(); ++i) {
      Point track[host::kSeqLen];
      for (int t = 0; t < kObsLen; ++t) track[t] = scene.positions[i][t];
      for (int t = 0; t < kPredLen; ++t) track[kObsLen + t] = truth_->future[i][t];
      const Status status = host::published_goal(*tables_, track, Retrieved, Centres, &conditions_->goals[i]);
      if (status != Status::kOk) return status;
    }
    known.assign(conditions_->goals, conditions_->goals + n);
    conditions_->forward = 0;
    return Status::kOk;
  }

  std::shared_ptr<const host::GoalTables> tables_;
  Sampler sampler_;
  std::shared_ptr<ReleasedSamplerScratch> scratch_ = std::make_shared<ReleasedSamplerScratch>();
  std::shared_ptr<host::HostTruth> truth_ = std::make_shared<host::HostTruth>();
  std::shared_ptr<Conditions> conditions_ = std::make_shared<Conditions>();
  std::shared_ptr<Workspace> workspace_ = std::make_shared<Workspace>();
  std::shared_ptr<std::map<std::string, std::vector<Point>>> known_goals_ =
      std::make_shared<std::map<std::string, std::vector<Point>>>();
};

template <typename Model>
std::unique_ptr<host::HostPredictor> adapt(Model model) {
  return std::unique_ptr<host::HostPredictor>(new host::PredictorAdapter<Model>(std::move(model)));
}

#define TRAJMICRO_GENERATED_FIELDS(ns, model_name, split_name, source_text)                                     \
  model_name, split_name, models::ns::kModel, models::ns::kFamily, models::ns::kCoordinateDivisor, source_text, \
      models::ns::kProtocol, models::ns::kSampler, models::ns::kConditioned

#define TRAJMICRO_DEPLOYABLE(ns)                                                                            \
  static_assert(models::ns::kMaxAgents == host::kHostMaxAgents, "the tool's models take host scenes");      \
  using Deployable = GeneratedPredictor<models::ns::Workspace, &models::ns::predict<host::kHostMaxSamples>, \
                                        &models::ns::sample<host::kHostMaxSamples>>;

// A model whose forward reads only the scene: both protocols are the same predictor.
#define TRAJMICRO_GENERATED(ns, model_name, split_name, source_text)                                           \
  GeneratedModel {                                                                                             \
    TRAJMICRO_GENERATED_FIELDS(ns, model_name, split_name, source_text), [](const PredictorRequest& request) { \
      TRAJMICRO_DEPLOYABLE(ns)                                                                                 \
      return adapt(Deployable(request.sampler));                                                               \
    }                                                                                                          \
  }

// A goal-conditioned model: the deployable protocol runs its predict and sample; the published one
// takes its goals from the true future.
#define TRAJMICRO_GENERATED_CONDITIONED(ns, model_name, split_name, source_text)                                 \
  GeneratedModel {                                                                                               \
    TRAJMICRO_GENERATED_FIELDS(ns, model_name, split_name, source_text), [](const PredictorRequest& request) {   \
      TRAJMICRO_DEPLOYABLE(ns)                                                                                   \
      if (request.protocol != "published") return adapt(Deployable(request.sampler));                            \
      using Published =                                                                                          \
          PublishedPredictor<models::ns::Workspace, models::ns::Conditions, models::ns::kRetrieved,              \
                             models::ns::kPredictHypotheses, &models::ns::predict_given<host::kHostMaxSamples>>; \
      return adapt(Published(published_tables(request.train_dir), request.sampler));                             \
    }                                                                                                            \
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

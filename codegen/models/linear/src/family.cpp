// The linear family for trajmicro-codegen: three ops. The input rows, one Linear over every agent
// (the same call, element for element, as linear_reference), and the head.
#include "trajmicro/codegen/family.hpp"
#include "trajmicro/models/linear/features.hpp"
#include "trajmicro/models/linear/spec.hpp"
#include "trajmicro/prediction.hpp"
#include "trajmicro/sampling.hpp"

namespace trajmicro::codegen {
namespace {

constexpr int kOutputs = kPredLen * kStepGaussianFloats;

class LinearSource : public ModelSource {
 public:
  LinearSource(host::ModelSpec spec, host::ModelWeights weights)
      : spec_(std::move(spec)), weights_(std::move(weights)) {}

  BuiltModel build(int max_agents, bool) const override {
    const Size n = Size::symbol("n"), i = Size::symbol("i"), p = Size::symbol("p");
    BuiltModel model;
    model.kernels = shared_kernels();
    model.kernels.add("linear.build_input", {"::trajmicro::build_displacement_rows",
                                             {{"scene", Param::kScene}, {"x", Param::kOut}},
                                             [n](const CallArgs&) { return build_displacement_rows_flops(n); }});
    model.includes = {"trajmicro/models/linear/features.hpp"};
    model.facts.model = spec_.model;
    model.facts.family = "linear";
    model.facts.protocol = "deployable = published: the forward reads only the observed tracks";
    model.facts.sampler = kSampleFuturesSampler;
    model.facts.description = "one Linear layer on the observed displacements";
    model.facts.coordinate_divisor = spec_.coordinate_divisor;
    model.facts.max_step = spec_.max_step;
    for (const auto& [name, shape] : spec_.tensors) model.weights.push_back({name, shape, weights_[name]});
    const std::size_t m = static_cast<std::size_t>(max_agents);
    Graph& g = model.graph;
    g.tensors = {{"input", m * kLinearInputs, "(n, 16)"}, {"output", m * kOutputs, "(n, 12, 5)"}};
    g.ops.push_back(make_op(model.kernels, "input rows: the 8 observed displacements per agent",
                            {call("linear.build_input", {scene(), tensor("input")})}));
    g.ops.push_back(
        make_op(model.kernels, "head.weight, head.bias: (n, 16) -> (n, 60)",
                {call("linear", {tensor("input"), size(n), size(kLinearInputs), size(kLinearInputs),
                                 weight("head.weight"), weight("head.bias"), size(kOutputs), tensor("output")})}));
    g.ops.push_back(
        make_op(model.kernels, "the head: agent i's outputs as (12 steps, 5)",
                {loop("i", n,
                      {loop("p", kPredLen,
                            {call("step_gaussian",
                                  {tensor("output", i * kOutputs + p * kStepGaussianFloats), head_slot(p, i)})})})}));
    return model;
  }

 private:
  host::ModelSpec spec_;
  host::ModelWeights weights_;
};

std::unique_ptr<ModelSource> load_linear(const std::filesystem::path& spec_path,
                                         const std::filesystem::path& weights_path) {
  host::ModelSpec spec = host::load_linear_spec(spec_path);
  host::ModelWeights weights = host::load_weights(spec, host::SafetensorsFile::load(weights_path));
  return std::make_unique<LinearSource>(std::move(spec), std::move(weights));
}

}  // namespace

const Family& linear_family() {
  static const Family family{"linear", {host::kLinearModel}, load_linear};
  return family;
}

}  // namespace trajmicro::codegen

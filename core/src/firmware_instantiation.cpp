// Explicit instantiations of the header-only core templates, compiled with the firmware flags
// (C++17, -fno-exceptions, -fno-rtti). This proves the headers build as firmware code, and gives
// tests/check_firmware_symbols.sh real object code to inspect for heap, libm and iostream
// references.
#include "trajmicro/constant_velocity.hpp"
#include "trajmicro/metrics.hpp"
#include "trajmicro/sampling.hpp"
#include "trajmicro/validate.hpp"

namespace trajmicro {

constexpr int kProbeAgents = 16;
constexpr int kProbeSamples = 20;
using ProbeScene = Scene<kProbeAgents>;
using ProbePrediction = Prediction<kProbeAgents, kProbeSamples>;

template Status validate_scene<kProbeAgents>(const ProbeScene&, ValidationDetail*);
template Status sample_futures<kProbeAgents, kProbeSamples>(const ProbeScene&, ProbePrediction&, int, SampleKey);
template Status mean_trajectory<kProbeAgents, kProbeSamples>(const ProbeScene&, const ProbePrediction&,
                                                             Point (&)[kProbeAgents][kPredLen]);
template Status compute_agent_errors<kProbeAgents, kProbeSamples>(const ProbePrediction&,
                                                                  const Point (&)[kProbeAgents][kPredLen],
                                                                  const GroundTruth<kProbeAgents>&, float,
                                                                  AgentErrors (&)[kProbeAgents]);
template Status ConstantVelocity::predict<kProbeAgents, kProbeSamples>(const ProbeScene&, ProbePrediction&) const;

}  // namespace trajmicro

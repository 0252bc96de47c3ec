// How a model family plugs into trajmicro-codegen.
//
// A family (codegen/models/<family>/, docs/architecture.md) reads its own spec and weights and, for
// a MaxAgents and a kernel set, builds a BuiltModel: the op graph over arena tensors, the kernel
// table it calls (the shared kernels plus its own, e.g. its input builder), its weight tensors and
// the facts the generated header and banner state. Everything after that — arena plan, FLOPs,
// weights as hex floats, the C++ and C interfaces, the banner, the report — is the shared emitter's
// (emit.hpp), the same for every family. The generator picks the family by the spec's "model"
// field (host::ModelSpec, the fields every spec shares); the registry is written by CMake from the
// family folders (cmake/ModelFamilies.cmake).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "trajmicro/codegen/graph.hpp"
#include "trajmicro/codegen/kernels.hpp"

namespace trajmicro::codegen {

inline constexpr int kMinMaxAgents = 1;
inline constexpr int kMaxMaxAgents = 256;  // the widest row the fast kernels take (kMaxRowLength)

struct WeightTensor {
  std::string name;  // the family's name for it (spec order)
  std::vector<std::int64_t> shape;
  std::vector<float> values;  // row-major, as stored
};

// What the generated header states about the model, beyond its sizes.
struct ModelFacts {
  std::string model;            // the spec's "model" field, e.g. "multiclass-sgcn"
  std::string family;           // the family's folder name, e.g. "sgcn"
  std::string protocol;         // which evaluation protocol the forward satisfies, one line
  std::string sampler;          // how sample() draws futures, one line
  std::string description;      // one line for the banner, e.g. "class features, adaptive head-mean mask"
  bool class_features = false;  // does the forward read Scene::class_ids?
  bool conditioned = false;     // does the forward read ForwardConditions (goals, forward key)?
  // The largest |head output| any valid input can give, proven from the weights by the family (0:
  // none). A conditioned model's sample() relies on it (<= kMaxLogSigma) to write samples as it goes.
  float head_bound = 0.0f;
  float coordinate_divisor = 1.0f;  // model units = source units / divisor (10 for SDD pixels)
  float max_step = 0.0f;            // the longest observed |dx|, |dy| (model units) the forward accepts
};

// The goal database of a goal-conditioned model's deployable entry points (predict and sample find
// each agent's goals in it: core's goals::nearest_entries and goals::goal_hypotheses), emitted as
// const tables beside the weights.
struct GoalDatabaseTables {
  std::vector<float> features;    // entries x goals::kFeatureSteps x 2
  std::vector<float> self_terms;  // entries
  std::vector<float> finals;      // entries x 2
  int retrieved = 0;              // nearest entries clustered per agent
  int hypotheses = 0;             // predict()'s k-means centres (its goal: the largest cluster's)
  std::string source;             // one line for the banner: what the entries were made from
  int entries() const { return static_cast<int>(self_terms.size()); }
};

struct BuiltModel {
  Graph graph;
  KernelTable kernels;
  std::vector<WeightTensor> weights;
  ModelFacts facts;
  std::vector<std::string> includes;  // headers of the family's own kernels, for the generated source
  GoalDatabaseTables goal_database;   // conditioned models only (then entries() > 0)
};

// One spec and its weights, read and checked by its family.
class ModelSource {
 public:
  virtual ~ModelSource() = default;
  // Throws CodegenError for a MaxAgents the family cannot build.
  virtual BuiltModel build(int max_agents, bool fast_kernels) const = 0;
};

struct Family {
  std::string name;                 // the folder under codegen/models
  std::vector<std::string> models;  // the spec "model" values it reads
  // Reads the spec at `spec` and the weights at `weights` (already checked against the spec's
  // sha256 by the caller); throws on anything malformed.
  std::unique_ptr<ModelSource> (*load)(const std::filesystem::path& spec, const std::filesystem::path& weights);
};

// Every family of this build (generated from codegen/models/*), and the one that reads `model`.
const std::vector<Family>& families();
const Family& family_for_model(const std::string& model);  // throws CodegenError if none

}  // namespace trajmicro::codegen

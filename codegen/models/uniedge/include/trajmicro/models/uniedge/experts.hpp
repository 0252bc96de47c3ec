// UniEdge's expert set and the goal databases made from it (host side: the generator writes a
// database into the generated model's flash; the evaluation tool retrieves from the whole set).
//
// The expert set of a split is every 20-step trajectory of its training files as the released
// training loader sees them (docs/models.md "Goals and protocols"; the same rules as
// training/trajmicro_train/uniedge_goals.py expert_set):
//   - files in name order; per file the 24 rotations 0, 15, ..., 345 degrees about the world origin,
//     x' = x cos a + y (-sin a), y' = x sin a + y cos a in double, then rounded to 4 decimals
//     (numpy_round4);
//   - windows of 20 consecutive unique frames, start ascending; in each, the agents whose rows span
//     its first and last frame, by ascending id (one agent is enough; an agent that spans a window
//     with other than 20 rows is an error, as it is for the released loader);
//   - an expert is its 20 displacements, d[0] = 0, d[t] = p[t] - p[t - 1] in double, stored as
//     float (the loader's tensors).
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <vector>

#include "trajmicro/goals.hpp"
#include "trajmicro/host/dataset.hpp"

namespace trajmicro::host {

inline constexpr int kExpertRotations = 24;  // 15 degrees apart

using ExpertTrack = std::array<Point, kSeqLen>;  // displacements, d[0] = 0

// Throws std::runtime_error naming the file for an unreadable or malformed file, or an agent that
// spans a window with a gap.
std::vector<ExpertTrack> read_expert_set(const std::filesystem::path& train_dir);

enum class GoalProtocol {
  kPublished,   // the matching feature over all 20 steps (reads the first future step)
  kDeployable,  // over the 8 observed steps only
};

// A goal database's tables (goals::GoalDatabase views them): per entry the matching feature
// (goals::displacement_feature over 20 or 8 steps), its soft-DTW self term (goals::soft_dtw with
// gamma kGoalGamma) and the final step's displacement d[19].
struct GoalTables {
  std::vector<Point> features;  // entries x kFeatureSteps
  std::vector<float> self_terms;
  std::vector<Point> finals;
  std::vector<std::size_t> experts;  // the expert each entry was made from
  int entries() const { return static_cast<int>(finals.size()); }
  goals::GoalDatabase view() const { return {entries(), features.data(), self_terms.data(), finals.data()}; }
};

// The experts a database of `size` entries keeps out of `count`: entry j is expert
// floor(j * count / size), evenly spaced in expert order (files and rotations alike); size 0 or
// >= count keeps all.
std::vector<std::size_t> database_experts(std::size_t count, std::size_t size);

// Throws std::runtime_error if a kept expert gives a non-finite feature or self term, or a feature
// beyond goals::kMaxFeatureMagnitude.
GoalTables goal_tables(const std::vector<ExpertTrack>& experts, const std::vector<std::size_t>& kept,
                       GoalProtocol protocol);

// The published protocol's goal of one agent (docs/models.md "Goals and protocols"): the matching
// feature over its 20 positions (8 observed, then the 12 true future ones), its `retrieved` nearest
// entries of a kPublished table, `centres` k-means centres of their final steps (seed 0), and of
// those the one nearest to its true final step's displacement (positions[19] - positions[18]; ties
// to the lower index). Errors as goals::nearest_entries and goals::goal_hypotheses.
Status published_goal(const GoalTables& published, const Point* positions, int retrieved, int centres, Point* goal);

}  // namespace trajmicro::host

// Goal retrieval's dense algebra, firmware-safe: soft-DTW between short 2-D sequences and k-means
// over 2-D points, in static memory (fixed maximum sizes, no heap) with a bounded iteration count.
// UniEdge matches an agent's observed motion against a goal database with normalised soft-DTW and
// clusters the nearest experts' final displacements with k-means (issue 16, UniEdge's goal retrieval);
// BP-SGCN clusters behaviour features the same way.
//
// Bits: every sum runs in the order stated per function, with det::exp / det::log for the
// transcendentals, so each target computes the same bits (tests/target: the goal_math digest).
// Soft-DTW keeps its table in a plain array of the maximum size on the stack; k-means works on
// plain per-point arrays (the caller's for kmeans_large).
#pragma once

#include <cstdint>

#include "trajmicro/scene.hpp"
#include "trajmicro/status.hpp"

namespace trajmicro::goals {

inline constexpr int kMaxSequence = kObsLen + kPredLen;  // soft-DTW sequences: up to a whole track
inline constexpr int kMaxPoints = 256;                   // k-means inputs
inline constexpr int kMaxCentres = 32;                   // k-means centres

// Soft-DTW (Cuturi & Blondel, ICML 2017) with the squared Euclidean cost
// d(i, j) = dx * dx + dy * dy, dx = a[i].x - b[j].x:
//   R(0, 0) = 0, R(i, 0) = R(0, j) = +Inf,
//   R(i, j) = d(i - 1, j - 1) + softmin(R(i - 1, j - 1), R(i - 1, j), R(i, j - 1)),
//   softmin(r...) = m - gamma * log(sum over the finite r, in that order, of exp(-(r - m) / gamma)),
//   m the least of them; the value is R(len_a, len_b).
// 1 <= len <= kMaxSequence, gamma finite and > 0 (else kInvalidArgument), finite coordinates of
// magnitude <= kMaxAbsCoordinate (else kNonFiniteInput / kCoordinateOutOfRange). *value is
// written only on kOk.
Status soft_dtw(const Point* a, int len_a, const Point* b, int len_b, float gamma, float* value);

// The normalised divergence soft_dtw(a, b) - 0.5 * (soft_dtw(a, a) + soft_dtw(b, b)): 0 for
// a == b, the matching score of goal retrieval (gamma = 2 as released).
Status soft_dtw_divergence(const Point* a, int len_a, const Point* b, int len_b, float gamma, float* value);

inline constexpr int kMaxLargePoints = 1024;  // kmeans_large inputs

struct KMeansOptions {
  int centres = 20;          // 1 ..kMaxCentres, at most the number of points
  int max_iterations = 100;  // Lloyd iterations, 1 ..; stops early once no assignment changes
  std::uint64_t seed = 0;    // the k-means++ draws (Philox, rng.hpp)
  int inits = 1;             // runs from different seedings (init r draws with counter word 2 = r);
                             // the one of least inertia is kept (the first on ties)
};

// k-means on `count` points (1 <= count <= kMaxPoints): greedy k-means++ seeding (scikit-learn's
// algorithm, our draws: the first centre uniform, each next one the best of 2 + floor(ln k)
// candidates drawn with probability proportional to the squared distance to the nearest chosen
// centre), then Lloyd iterations: each point to its nearest centre (ties to the lower index), each
// centre the mean of its points summed in index order (a centre left without points keeps its
// place). centres: options.centres points; assignment (may be null): count indices. Outputs
// written only on kOk.
Status kmeans(const Point* points, int count, const KMeansOptions& options, Point* centres, int* assignment);

// The same on up to kMaxLargePoints points, its per-point arrays in the caller's scratch (about 16
// KiB: too much for every caller's stack). Inertia: the sum in index order of each point's squared
// distance to its nearest centre.
struct KMeansLargeScratch {
  float nearest[kMaxLargePoints], candidate_nearest[kMaxLargePoints], best_nearest[kMaxLargePoints];
  int owner[kMaxLargePoints];
};
Status kmeans_large(const Point* points, int count, const KMeansOptions& options, Point* centres,
                    KMeansLargeScratch& scratch);

// ---- Goal retrieval (UniEdge, docs/models.md "Goal retrieval as released") ------------------------

inline constexpr int kFeatureSteps = kObsLen;  // the matching feature: 8 steps
inline constexpr float kGoalGamma = 2.0f;      // soft-DTW's gamma, as released
inline constexpr int kMaxRetrieved = 128;      // nearest entries kept (the released retrieval keeps 100)

// The matching feature of one track of `steps` positions (2 <= steps <= kMaxSequence): numpy's
// gradient, spacing 0.6, of its displacements d (d[0] = 0, d[t] = p[t] - p[t-1]):
// g[0] = (d[1] - d[0]) / 0.6, g[t] = (d[t + 1] - d[t - 1]) / 1.2, g[steps - 1] = (d[steps - 1] -
// d[steps - 2]) / 0.6; feature = g[0 .. min(steps, 8)). Deployable: the 8 observed positions.
// Published (host only): all 20, so g[7] reads the first future step. Null pointers or steps
// outside [2, kMaxSequence] give kInvalidArgument (feature untouched); non-finite positions give a
// non-finite feature, which nearest_entries refuses.
Status matching_feature(const Point* positions, int steps, Point* feature);
// The same feature from the displacements d[0 .. steps) themselves (d[0] as given: 0 for a track's
// first step), for a goal database built from stored displacements. Errors as matching_feature.
Status displacement_feature(const Point* displacements, int steps, Point* feature);

// A goal database: per entry an 8-step matching feature, its soft-DTW self term
// soft_dtw(feature, feature, kGoalGamma) (precomputed) and the entry's final-step displacement.
struct GoalDatabase {
  int entries = 0;
  const Point* features = nullptr;    // entries x kFeatureSteps
  const float* self_terms = nullptr;  // entries
  const Point* finals = nullptr;      // entries
};

// The `count` entries nearest to `feature` (kFeatureSteps points) by normalised soft-DTW,
// soft_dtw(f, e) - 0.5 (soft_dtw(f, f) + self_term(e)), ascending, ties to the lower index, into
// nearest[0 .. count). 1 <= count <= min(kMaxRetrieved, entries), non-null arrays, else
// kInvalidArgument; a non-finite feature gives kNonFiniteInput, a component beyond
// kMaxFeatureMagnitude kCoordinateOutOfRange (so every soft-DTW value stays finite, which the
// tuned kernel needs; the database's own features must stay within it too). Cost: one soft-DTW
// per entry.
inline constexpr float kMaxFeatureMagnitude = 1.0e7f;  // tracks within kMaxAbsCoordinate give < 3.4e6
Status nearest_entries(const GoalDatabase& db, const Point* feature, int count, int* nearest);

// Goal hypotheses from retrieved entries: k-means (options.centres of them; options.seed) of the
// entries' final displacements, the centres ordered by cluster size, largest first (ties: the
// lower centre index); sizes[h] (may be null) the cluster sizes in that order. Errors as kmeans'.
Status goal_hypotheses(const GoalDatabase& db, const int* nearest, int count, const KMeansOptions& options,
                       Point* goals, int* sizes);

}  // namespace trajmicro::goals

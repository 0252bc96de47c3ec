// Goal retrieval's dense algebra, firmware-safe: soft-DTW between short 2-D sequences and k-means
// over 2-D points, in static memory (fixed maximum sizes, no heap) with a bounded iteration count.
// UniEdge matches an agent's observed motion against a goal database with normalised soft-DTW and
// clusters the nearest experts' final displacements with k-means (issue 16, UniEdge's goal retrieval);
// BP-SGCN clusters behaviour features the same way.
//
// Bits: every sum runs in the order stated per function, with det::exp / det::log for the
// transcendentals, so each target computes the same bits (tests/target: the goal_math digest).
// The implementation keeps its tables in Eigen matrices of fixed maximum size (storage only; the
// reductions are written out, since Eigen may reorder a vectorised sum).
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

struct KMeansOptions {
  int centres = 20;          // 1 ..kMaxCentres, at most the number of points
  int max_iterations = 100;  // Lloyd iterations, 1 ..; stops early once no assignment changes
  std::uint64_t seed = 0;    // the k-means++ draws (Philox, rng.hpp)
};

// k-means on `count` points (1 <= count <= kMaxPoints): greedy k-means++ seeding (scikit-learn's
// algorithm, our draws: the first centre uniform, each next one the best of 2 + floor(ln k)
// candidates drawn with probability proportional to the squared distance to the nearest chosen
// centre), then Lloyd iterations: each point to its nearest centre (ties to the lower index), each
// centre the mean of its points summed in index order (a centre left without points keeps its
// place). centres: options.centres points; assignment (may be null): count indices. Outputs
// written only on kOk.
Status kmeans(const Point* points, int count, const KMeansOptions& options, Point* centres, int* assignment);

}  // namespace trajmicro::goals

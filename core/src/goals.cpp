// Soft-DTW and k-means (goals.hpp). Soft-DTW's table is a plain array of the maximum size on the
// stack; k-means' per-point arrays likewise (kmeans: the stack; kmeans_large: the caller's). Only
// freestanding headers are used, so the goal math builds on every preset (aarch64-virt included).
#include "trajmicro/goals.hpp"

#include "trajmicro/kernels/fast.hpp"
#include "trajmicro/rng.hpp"

namespace trajmicro::goals {
namespace {

constexpr float kInfinity = __builtin_inff();
constexpr int kNearestChunk = 64;  // nearest_entries: database entries per soft-DTW kernel call

// k-means' per-point working arrays (kmeans: on the stack, kMaxPoints each; kmeans_large: the
// caller's KMeansLargeScratch).
struct KMeansScratch {
  float* nearest;
  float* candidate_nearest;
  float* best_nearest;
  int* owner;
};

bool is_finite(float v) { return v - v == 0.0f; }

// kOk, or why the points cannot be used (validate.hpp's rules for coordinates).
Status check_points(const Point* p, int count) {
  for (int i = 0; i < count; ++i) {
    if (!is_finite(p[i].x) || !is_finite(p[i].y)) return Status::kNonFiniteInput;
  }
  for (int i = 0; i < count; ++i) {
    if (p[i].x > kMaxAbsCoordinate || p[i].x < -kMaxAbsCoordinate || p[i].y > kMaxAbsCoordinate ||
        p[i].y < -kMaxAbsCoordinate)
      return Status::kCoordinateOutOfRange;
  }
  return Status::kOk;
}

float squared_distance(float ax, float ay, float bx, float by) {
  const float dx = ax - bx, dy = ay - by;
  return dx * dx + dy * dy;
}

// Points as the kernels' x, y pairs.
static_assert(sizeof(Point) == 2 * sizeof(float) && alignof(Point) == alignof(float), "Point is two floats");
const float* as_floats(const Point* p) { return reinterpret_cast<const float*>(p); }
static_assert(kMaxSequence <= kernels::ref::kMaxSoftDtwLength, "soft-DTW takes whole tracks");

float soft_dtw_checked(const Point* a, int len_a, const Point* b, int len_b, float gamma) {
  float value;
  kernels::ref::soft_dtw_batch(as_floats(a), len_a, as_floats(b), len_b, 1, gamma, &value);
  return value;
}

Status check_soft_dtw(const Point* a, int len_a, const Point* b, int len_b, float gamma, const float* value) {
  if (a == nullptr || b == nullptr || value == nullptr) return Status::kInvalidArgument;
  if (len_a < 1 || len_a > kMaxSequence || len_b < 1 || len_b > kMaxSequence) return Status::kInvalidArgument;
  if (!is_finite(gamma) || !(gamma > 0.0f)) return Status::kInvalidArgument;
  const Status status = check_points(a, len_a);
  return status != Status::kOk ? status : check_points(b, len_b);
}

// Index of the centre nearest to point i (ties to the lower index).
int nearest_centre(const Point& point, const Point* centres, int count) {
  int best = 0;
  float best_distance = kInfinity;
  for (int c = 0; c < count; ++c) {
    const float d = squared_distance(point.x, point.y, centres[c].x, centres[c].y);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

// Greedy k-means++ (Arthur & Vassilvitskii 2007, with scikit-learn's local trials): centre 0 a
// uniform draw; for each next centre, 2 + floor(ln k) candidates drawn with probability d^2 / sum
// of d^2 (d: the distance to the nearest chosen centre; the candidate is the first point whose
// running sum in index order reaches the draw), and the one leaving the least total d^2 is kept
// (the first on ties). Draws: Philox keyed by the seed, counter (centre, trial, init, 0).
void seed_centres(const Point* points, int count, const KMeansOptions& options, int init, Point* centres,
                  KMeansScratch& s) {
  int trials = 2;
  const int ln_thresholds[] = {3, 8, 21, 55};  // e^1..e^4 rounded up: trials = 2 + floor(ln k)
  for (int threshold : ln_thresholds) trials += options.centres >= threshold ? 1 : 0;
  auto draw = [&options, init](int centre, int trial) {
    return draw_block(options.seed, SampleCounter{static_cast<std::uint32_t>(centre), static_cast<std::uint32_t>(trial),
                                                  static_cast<std::uint32_t>(init), 0u});
  };
  const int first =
      static_cast<int>((static_cast<std::uint64_t>(draw(0, 0).v[0] >> 8) * static_cast<std::uint64_t>(count)) >> 24);
  centres[0] = points[first];
  float total = 0.0f;
  for (int i = 0; i < count; ++i) {
    s.nearest[i] = squared_distance(points[i].x, points[i].y, centres[0].x, centres[0].y);
    total += s.nearest[i];
  }
  for (int c = 1; c < options.centres; ++c) {
    int best = -1;
    float best_total = kInfinity;
    for (int trial = 0; trial < trials; ++trial) {
      const float target = uniform_co(draw(c, trial).v[0]) * total;
      int candidate = count - 1;
      float running = 0.0f;
      for (int i = 0; i < count; ++i) {
        running += s.nearest[i];
        if (running >= target) {
          candidate = i;
          break;
        }
      }
      float candidate_total = 0.0f;
      for (int i = 0; i < count; ++i) {
        const float d = squared_distance(points[i].x, points[i].y, points[candidate].x, points[candidate].y);
        s.candidate_nearest[i] = d < s.nearest[i] ? d : s.nearest[i];
        candidate_total += s.candidate_nearest[i];
      }
      if (candidate_total < best_total || best < 0) {
        best = candidate;
        best_total = candidate_total;
        for (int i = 0; i < count; ++i) s.best_nearest[i] = s.candidate_nearest[i];
      }
    }
    centres[c] = points[best];
    for (int i = 0; i < count; ++i) s.nearest[i] = s.best_nearest[i];
    total = best_total;
  }
}

// One k-means run (seeding `init`, then Lloyd iterations) into centres; returns its inertia, the
// sum in index order of each point's squared distance to its nearest centre.
float kmeans_run(const Point* points, int count, const KMeansOptions& options, int init, Point* centres,
                 KMeansScratch& s) {
  seed_centres(points, count, options, init, centres, s);
  Point sums[kMaxCentres];
  int members[kMaxCentres];
  for (int i = 0; i < count; ++i) s.owner[i] = -1;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    bool changed = false;
    for (int i = 0; i < count; ++i) {
      const int nearest = nearest_centre(points[i], centres, options.centres);
      changed = changed || nearest != s.owner[i];
      s.owner[i] = nearest;
    }
    if (!changed) break;
    for (int k = 0; k < options.centres; ++k) {
      sums[k] = Point{0.0f, 0.0f};
      members[k] = 0;
    }
    for (int i = 0; i < count; ++i) {  // the sums run in index order
      sums[s.owner[i]].x += points[i].x;
      sums[s.owner[i]].y += points[i].y;
      ++members[s.owner[i]];
    }
    for (int k = 0; k < options.centres; ++k) {
      if (members[k] > 0) {
        const float m = static_cast<float>(members[k]);
        centres[k] = Point{sums[k].x / m, sums[k].y / m};
      }
    }
  }
  float inertia = 0.0f;
  for (int i = 0; i < count; ++i) {
    const Point& c = centres[nearest_centre(points[i], centres, options.centres)];
    inertia += squared_distance(points[i].x, points[i].y, c.x, c.y);
  }
  return inertia;
}

Status kmeans_checked(const Point* points, int count, int max_points, const KMeansOptions& options, Point* centres,
                      int* assignment, KMeansScratch& s) {
  if (points == nullptr || centres == nullptr) return Status::kInvalidArgument;
  if (count < 1 || count > max_points || options.centres < 1 || options.centres > kMaxCentres ||
      options.centres > count || options.max_iterations < 1 || options.inits < 1)
    return Status::kInvalidArgument;
  const Status status = check_points(points, count);
  if (status != Status::kOk) return status;
  Point best[kMaxCentres], run[kMaxCentres];
  float best_inertia = kInfinity;
  for (int init = 0; init < options.inits; ++init) {
    const float inertia = kmeans_run(points, count, options, init, run, s);
    if (init == 0 || inertia < best_inertia) {
      best_inertia = inertia;
      for (int k = 0; k < options.centres; ++k) best[k] = run[k];
    }
  }
  for (int k = 0; k < options.centres; ++k) centres[k] = best[k];
  if (assignment != nullptr) {
    for (int i = 0; i < count; ++i) assignment[i] = nearest_centre(points[i], best, options.centres);
  }
  return Status::kOk;
}

}  // namespace

Status soft_dtw(const Point* a, int len_a, const Point* b, int len_b, float gamma, float* value) {
  const Status status = check_soft_dtw(a, len_a, b, len_b, gamma, value);
  if (status != Status::kOk) return status;
  *value = soft_dtw_checked(a, len_a, b, len_b, gamma);
  return Status::kOk;
}

Status soft_dtw_divergence(const Point* a, int len_a, const Point* b, int len_b, float gamma, float* value) {
  const Status status = check_soft_dtw(a, len_a, b, len_b, gamma, value);
  if (status != Status::kOk) return status;
  const float ab = soft_dtw_checked(a, len_a, b, len_b, gamma);
  const float aa = soft_dtw_checked(a, len_a, a, len_a, gamma);
  const float bb = soft_dtw_checked(b, len_b, b, len_b, gamma);
  *value = ab - 0.5f * (aa + bb);
  return Status::kOk;
}

Status kmeans(const Point* points, int count, const KMeansOptions& options, Point* centres, int* assignment) {
  float nearest[kMaxPoints], candidate_nearest[kMaxPoints], best_nearest[kMaxPoints];  // on the stack
  int owner[kMaxPoints];
  KMeansScratch s{nearest, candidate_nearest, best_nearest, owner};
  return kmeans_checked(points, count, kMaxPoints, options, centres, assignment, s);
}

Status kmeans_large(const Point* points, int count, const KMeansOptions& options, Point* centres,
                    KMeansLargeScratch& scratch) {
  KMeansScratch s{scratch.nearest, scratch.candidate_nearest, scratch.best_nearest, scratch.owner};
  return kmeans_checked(points, count, kMaxLargePoints, options, centres, nullptr, s);
}

Status matching_feature(const Point* positions, int steps, Point* feature) {
  if (positions == nullptr || feature == nullptr || steps < 2 || steps > kMaxSequence) return Status::kInvalidArgument;
  Point d[kMaxSequence] = {};  // d[0] = 0
  for (int t = 1; t < steps; ++t)
    d[t] = Point{positions[t].x - positions[t - 1].x, positions[t].y - positions[t - 1].y};
  return displacement_feature(d, steps, feature);
}

Status displacement_feature(const Point* displacements, int steps, Point* feature) {
  if (displacements == nullptr || feature == nullptr || steps < 2 || steps > kMaxSequence)
    return Status::kInvalidArgument;
  float dx[kMaxSequence], dy[kMaxSequence];
  for (int t = 0; t < steps; ++t) {
    dx[t] = displacements[t].x;
    dy[t] = displacements[t].y;
  }
  const int kept = steps < kFeatureSteps ? steps : kFeatureSteps;
  for (int t = 0; t < kept; ++t) {
    if (t == 0) {
      feature[t] = Point{(dx[1] - dx[0]) / 0.6f, (dy[1] - dy[0]) / 0.6f};
    } else if (t == steps - 1) {
      feature[t] = Point{(dx[t] - dx[t - 1]) / 0.6f, (dy[t] - dy[t - 1]) / 0.6f};
    } else {
      feature[t] = Point{(dx[t + 1] - dx[t - 1]) / 1.2f, (dy[t + 1] - dy[t - 1]) / 1.2f};
    }
  }
  return Status::kOk;
}

Status nearest_entries(const GoalDatabase& db, const Point* feature, int count, int* nearest) {
  if (feature == nullptr || nearest == nullptr || db.features == nullptr || db.self_terms == nullptr)
    return Status::kInvalidArgument;
  if (count < 1 || count > kMaxRetrieved || count > db.entries) return Status::kInvalidArgument;
  for (int t = 0; t < kFeatureSteps; ++t) {
    if (!is_finite(feature[t].x) || !is_finite(feature[t].y)) return Status::kNonFiniteInput;
  }
  for (int t = 0; t < kFeatureSteps; ++t) {
    if (feature[t].x > kMaxFeatureMagnitude || feature[t].x < -kMaxFeatureMagnitude ||
        feature[t].y > kMaxFeatureMagnitude || feature[t].y < -kMaxFeatureMagnitude)
      return Status::kCoordinateOutOfRange;
  }
  const float own = soft_dtw_checked(feature, kFeatureSteps, feature, kFeatureSteps, kGoalGamma);
  float kept[kMaxRetrieved];
  float chunk[kNearestChunk];  // the soft-DTW values of entries first .. first + kNearestChunk
  int filled = 0;
  for (int e = 0; e < db.entries; ++e) {
    const int first = e - e % kNearestChunk;
    if (e == first) {
      const int n = db.entries - first < kNearestChunk ? db.entries - first : kNearestChunk;
      kernels::fast::soft_dtw_batch(as_floats(feature), kFeatureSteps, as_floats(db.features + first * kFeatureSteps),
                                    kFeatureSteps, n, kGoalGamma, chunk);
    }
    const float d = chunk[e - first] - 0.5f * (own + db.self_terms[e]);
    if (filled == count && !(d < kept[count - 1])) continue;  // not nearer than the farthest kept
    int at = filled < count ? filled++ : count - 1;
    // Insert after every kept entry that is not farther: equal divergences keep index order.
    while (at > 0 && d < kept[at - 1]) {
      kept[at] = kept[at - 1];
      nearest[at] = nearest[at - 1];
      --at;
    }
    kept[at] = d;
    nearest[at] = e;
  }
  return Status::kOk;
}

Status goal_hypotheses(const GoalDatabase& db, const int* nearest, int count, const KMeansOptions& options,
                       Point* goals, int* sizes) {
  if (nearest == nullptr || goals == nullptr || db.finals == nullptr) return Status::kInvalidArgument;
  if (count < 1 || count > kMaxRetrieved || count > kMaxPoints) return Status::kInvalidArgument;
  Point finals[kMaxRetrieved];
  for (int i = 0; i < count; ++i) {
    if (nearest[i] < 0 || nearest[i] >= db.entries) return Status::kInvalidArgument;
    finals[i] = db.finals[nearest[i]];
  }
  Point centres[kMaxCentres];
  int owner[kMaxRetrieved];
  const Status status = kmeans(finals, count, options, centres, owner);
  if (status != Status::kOk) return status;
  int members[kMaxCentres] = {}, order[kMaxCentres];
  for (int i = 0; i < count; ++i) ++members[owner[i]];
  for (int c = 0; c < options.centres; ++c) {
    int at = c;  // insertion by size, larger first; equal sizes keep centre order
    while (at > 0 && members[c] > members[order[at - 1]]) {
      order[at] = order[at - 1];
      --at;
    }
    order[at] = c;
  }
  for (int h = 0; h < options.centres; ++h) {
    goals[h] = centres[order[h]];
    if (sizes != nullptr) sizes[h] = members[order[h]];
  }
  return Status::kOk;
}

}  // namespace trajmicro::goals

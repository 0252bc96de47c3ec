#include "trajmicro/models/uniedge/experts.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace trajmicro::host {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Row indices (kSeqLen each, by step) of every (window, agent) that spans its window, windows by
// start, agents by ascending id.
std::vector<std::array<std::size_t, kSeqLen>> trajectory_rows(const std::vector<TrackRow>& rows,
                                                              const std::string& file) {
  std::vector<double> frames;
  for (const TrackRow& r : rows) frames.push_back(r.frame);
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  // Per agent (ascending id): its rows as (frame index, row), by frame index, file order within one.
  std::map<double, std::vector<std::pair<std::size_t, std::size_t>>> by_agent;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto at = std::lower_bound(frames.begin(), frames.end(), rows[r].frame);
    by_agent[rows[r].agent_id].push_back({static_cast<std::size_t>(at - frames.begin()), r});
  }
  std::vector<std::pair<std::pair<std::size_t, double>, std::array<std::size_t, kSeqLen>>> found;
  for (auto& [agent, mine] : by_agent) {
    std::stable_sort(mine.begin(), mine.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t j = 0; j < mine.size(); ++j) {
      const std::size_t start = mine[j].first;
      if (j > 0 && mine[j - 1].first == start) continue;  // one candidate per start frame
      // The agent's rows with frame index in [start, start + kSeqLen).
      std::size_t end = j;
      while (end < mine.size() && mine[end].first < start + kSeqLen) ++end;
      if (mine[end - 1].first != start + kSeqLen - 1) continue;  // does not span the window
      if (end - j != static_cast<std::size_t>(kSeqLen)) {
        throw std::runtime_error(file + ": agent " + std::to_string(agent) + " spans the window at frame index " +
                                 std::to_string(start) + " with " + std::to_string(end - j) + " rows");
      }
      std::array<std::size_t, kSeqLen> index{};
      for (int t = 0; t < kSeqLen; ++t)
        index[static_cast<std::size_t>(t)] = mine[j + static_cast<std::size_t>(t)].second;
      found.push_back({{start, agent}, index});
    }
  }
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::array<std::size_t, kSeqLen>> out;
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

}  // namespace

std::vector<ExpertTrack> read_expert_set(const std::filesystem::path& train_dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(train_dir)) {
    if (entry.path().extension() == ".txt") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end(),
            [](const auto& a, const auto& b) { return a.filename().string() < b.filename().string(); });
  if (files.empty()) throw std::runtime_error(train_dir.string() + ": no .txt track files");
  std::vector<ExpertTrack> experts;
  for (const auto& path : files) {
    const ReadResult read = read_track_file(path, DatasetFormat::kEthUcy, MalformedPolicy::kFail);
    if (!read.ok) {
      const std::string why = read.diagnostics.empty() ? "unreadable" : read.diagnostics.front().message;
      throw std::runtime_error(path.string() + ": " + why);
    }
    const auto index = trajectory_rows(read.rows, path.filename().string());
    for (int r = 0; r < kExpertRotations; ++r) {
      const double alpha = static_cast<double>(15 * r) * kPi / 180.0;
      const double c = std::cos(alpha), s = std::sin(alpha);
      for (const auto& rows : index) {
        ExpertTrack track{};
        double prev_x = 0.0, prev_y = 0.0;
        for (int t = 0; t < kSeqLen; ++t) {
          const TrackRow& row = read.rows[rows[static_cast<std::size_t>(t)]];
          const double x = numpy_round4(row.x * c + row.y * -s);
          const double y = numpy_round4(row.x * s + row.y * c);
          if (t > 0)
            track[static_cast<std::size_t>(t)] = Point{static_cast<float>(x - prev_x), static_cast<float>(y - prev_y)};
          prev_x = x;
          prev_y = y;
        }
        experts.push_back(track);
      }
    }
  }
  return experts;
}

std::vector<std::size_t> database_experts(std::size_t count, std::size_t size) {
  std::vector<std::size_t> kept;
  if (size == 0 || size >= count) {
    for (std::size_t e = 0; e < count; ++e) kept.push_back(e);
    return kept;
  }
  for (std::size_t j = 0; j < size; ++j) kept.push_back(j * count / size);
  return kept;
}

GoalTables goal_tables(const std::vector<ExpertTrack>& experts, const std::vector<std::size_t>& kept,
                       GoalProtocol protocol) {
  const int steps = protocol == GoalProtocol::kPublished ? kSeqLen : kObsLen;
  GoalTables out;
  for (std::size_t e : kept) {
    const ExpertTrack& track = experts.at(e);
    Point feature[goals::kFeatureSteps];
    float self_term = 0.0f;
    if (goals::displacement_feature(track.data(), steps, feature) != Status::kOk ||
        goals::soft_dtw(feature, goals::kFeatureSteps, feature, goals::kFeatureSteps, goals::kGoalGamma, &self_term) !=
            Status::kOk) {
      throw std::runtime_error("expert " + std::to_string(e) + " gives no finite matching feature");
    }
    for (const Point& p : feature) {
      if (!(std::fabs(p.x) <= goals::kMaxFeatureMagnitude && std::fabs(p.y) <= goals::kMaxFeatureMagnitude))
        throw std::runtime_error("expert " + std::to_string(e) +
                                 "'s matching feature exceeds goals::kMaxFeatureMagnitude");
    }
    out.features.insert(out.features.end(), feature, feature + goals::kFeatureSteps);
    out.self_terms.push_back(self_term);
    out.finals.push_back(track[kSeqLen - 1]);
    out.experts.push_back(e);
  }
  return out;
}

Status published_goal(const GoalTables& published, const Point* positions, int retrieved, int centres, Point* goal) {
  Point feature[goals::kFeatureSteps];
  Status status = goals::matching_feature(positions, kSeqLen, feature);
  if (status != Status::kOk) return status;
  std::vector<int> nearest(static_cast<std::size_t>(retrieved));
  status = goals::nearest_entries(published.view(), feature, retrieved, nearest.data());
  if (status != Status::kOk) return status;
  goals::KMeansOptions options;
  options.centres = centres;
  Point found[goals::kMaxCentres];
  status = goals::goal_hypotheses(published.view(), nearest.data(), retrieved, options, found, nullptr);
  if (status != Status::kOk) return status;
  const Point final_step{positions[kSeqLen - 1].x - positions[kSeqLen - 2].x,
                         positions[kSeqLen - 1].y - positions[kSeqLen - 2].y};
  int best = 0;
  float best_distance = 0.0f;
  for (int c = 0; c < centres; ++c) {
    const float dx = found[c].x - final_step.x, dy = found[c].y - final_step.y;
    const float distance = dx * dx + dy * dy;
    if (c == 0 || distance < best_distance) {
      best = c;
      best_distance = distance;
    }
  }
  *goal = found[best];
  return Status::kOk;
}

}  // namespace trajmicro::host

#include "trajmicro/host/dataset.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unordered_map>

namespace trajmicro::host {
namespace {

constexpr std::string_view kWhitespace = " \t\r\n\v\f";

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(kWhitespace);
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(kWhitespace);
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view s, char delimiter) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto pos = s.find(delimiter, start);
    if (pos == std::string_view::npos) {
      fields.push_back(s.substr(start));
      return fields;
    }
    fields.push_back(s.substr(start, pos - start));
    start = pos + 1;
  }
}

// Strict decimal number: the whole field must parse, and the value must be finite.
bool parse_number(std::string_view field, double* out) {
  field = trim(field);
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty()) return false;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || ptr != field.data() + field.size()) return false;
  if (!std::isfinite(value)) return false;
  *out = value;
  return true;
}

bool is_integral(double v) { return std::nearbyint(v) == v; }
constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53: every integer up to it is a double

// numpy.round(x, 4): round-half-even of x * 10^4, divided back.
double round4(double v) { return std::nearbyint(v * 10000.0) / 10000.0; }

constexpr const char* kClassNames[kNumAgentClasses] = {"Cart", "Skater", "Bus", "Car", "Pedestrian", "Biker"};

}  // namespace

int sdd_class_index(std::string_view name) {
  for (int i = 0; i < kNumAgentClasses; ++i) {
    if (name == kClassNames[i]) return i;
  }
  return -1;
}

const char* agent_class_name(int class_index) {
  if (class_index < 0 || class_index >= kNumAgentClasses) return "none";
  return kClassNames[class_index];
}

void WindowStats::add(const WindowStats& other) {
  if (other.windows > 0) {
    min_agents = windows == 0 ? other.min_agents : std::min(min_agents, other.min_agents);
    max_agents = std::max(max_agents, other.max_agents);
  }
  windows += other.windows;
  agents += other.agents;
  dropped_for_gap += other.dropped_for_gap;
  dropped_for_duplicate += other.dropped_for_duplicate;
  irregular_step_windows += other.irregular_step_windows;
}

ReadResult parse_track_text(std::string_view text, const std::string& file_label, DatasetFormat format,
                            MalformedPolicy policy) {
  ReadResult result;
  result.ok = true;
  const char delimiter = format == DatasetFormat::kEthUcy ? '\t' : ' ';
  const std::size_t expected_columns = format == DatasetFormat::kEthUcy ? 4 : 5;
  std::size_t line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(text.substr(start, end - start));
    start = end + 1;
    ++line_number;
    if (line.empty()) continue;
    ++result.lines_read;

    auto reject = [&](std::string message) {
      result.diagnostics.push_back(Diagnostic{file_label, line_number, std::move(message)});
      ++result.lines_skipped;
      if (policy == MalformedPolicy::kFail) result.ok = false;
    };

    const auto fields = split(line, delimiter);
    if (fields.size() != expected_columns) {
      reject("expected " + std::to_string(expected_columns) + " columns, found " + std::to_string(fields.size()));
    } else {
      double values[4];
      std::size_t bad = 4;
      for (std::size_t c = 0; c < 4; ++c) {
        if (!parse_number(fields[c], &values[c])) {
          bad = c;
          break;
        }
      }
      static constexpr const char* kColumnNames[4] = {"frame", "agent id", "x", "y"};
      if (bad < 4) {
        reject(std::string("column ") + std::to_string(bad + 1) + " (" + kColumnNames[bad] +
               ") is not a finite number: '" + std::string(trim(fields[bad])) + "'");
      } else if (!is_integral(values[0]) || !is_integral(values[1])) {
        reject("frame and agent id must be integers");
      } else if (std::fabs(values[0]) > kMaxExactInteger || std::fabs(values[1]) > kMaxExactInteger) {
        // Beyond 2^53 neighbouring ids share one double, and beyond 2^63 the id does not fit the
        // 64-bit integer it is stored as: refused rather than merged or undefined.
        reject("frame and agent id must be at most 2^53 in magnitude");
      } else {
        std::int8_t class_id = kNoClass;
        bool class_ok = true;
        if (format == DatasetFormat::kSdd) {
          const int c = sdd_class_index(trim(fields[4]));
          if (c < 0) {
            reject("unknown SDD class '" + std::string(trim(fields[4])) + "'");
            class_ok = false;
          }
          class_id = static_cast<std::int8_t>(c);
        }
        if (class_ok) result.rows.push_back(TrackRow{values[0], values[1], values[2], values[3], class_id});
      }
    }
    if (!result.ok) return result;
  }
  return result;
}

ReadResult read_track_file(const std::filesystem::path& path, DatasetFormat format, MalformedPolicy policy) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ReadResult failed;
    failed.diagnostics.push_back(Diagnostic{path.string(), 0, "cannot open file"});
    return failed;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_track_text(text, path.filename().string(), format, policy);
}

std::vector<SceneWindow> build_windows(const std::vector<TrackRow>& rows, const std::string& file,
                                       const WindowOptions& options, WindowStats* stats) {
  WindowStats local;
  std::vector<SceneWindow> windows;

  // Unique frames, ascending, and the rows of each frame in file order.
  std::vector<double> frames;
  frames.reserve(rows.size());
  for (const auto& r : rows) frames.push_back(r.frame);
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  std::vector<std::vector<std::size_t>> frame_rows(frames.size());
  std::unordered_map<std::int64_t, int> dense_agent;
  std::vector<int> row_agent(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto f =
        static_cast<std::size_t>(std::lower_bound(frames.begin(), frames.end(), rows[r].frame) - frames.begin());
    frame_rows[f].push_back(r);
    const auto id = static_cast<std::int64_t>(rows[r].agent_id);
    const auto [it, inserted] = dense_agent.emplace(id, static_cast<int>(dense_agent.size()));
    row_agent[r] = it->second;
  }

  // Per-agent scratch, reset lazily per window via a stamp.
  const std::size_t num_agents = dense_agent.size();
  std::vector<std::size_t> stamp(num_agents, SIZE_MAX);
  std::vector<std::uint32_t> frame_mask(num_agents, 0);
  std::vector<int> row_count(num_agents, 0);
  std::vector<std::size_t> first_row(num_agents, 0);
  std::vector<std::array<std::size_t, kSeqLen>> step_row(num_agents);
  constexpr std::uint32_t kFullMask = (1u << kSeqLen) - 1u;

  for (std::size_t s = 0; s + kSeqLen <= frames.size(); ++s) {
    std::vector<int> present;
    for (int t = 0; t < kSeqLen; ++t) {
      for (const std::size_t r : frame_rows[s + static_cast<std::size_t>(t)]) {
        const int a = row_agent[r];
        if (stamp[a] != s) {
          stamp[a] = s;
          frame_mask[a] = 0;
          row_count[a] = 0;
          first_row[a] = r;
          present.push_back(a);
        }
        frame_mask[a] |= 1u << t;
        ++row_count[a];
        step_row[a][static_cast<std::size_t>(t)] = r;
      }
    }
    std::vector<int> kept;
    for (const int a : present) {
      const std::uint32_t m = frame_mask[a];
      const bool spans = (m & 1u) && (m >> (kSeqLen - 1)) & 1u;
      if (m == kFullMask && row_count[a] == kSeqLen) {
        kept.push_back(a);
      } else if (m == kFullMask) {
        ++local.dropped_for_duplicate;
      } else if (spans) {
        ++local.dropped_for_gap;
      }
    }
    if (kept.size() <= 1) continue;
    std::sort(kept.begin(), kept.end(),
              [&](int a, int b) { return rows[first_row[a]].agent_id < rows[first_row[b]].agent_id; });
    SceneWindow w;
    w.file = file;
    w.start_index = s;
    w.start_frame = frames[s];
    w.positions.reserve(kept.size() * kSeqLen);
    for (const int a : kept) {
      w.agent_ids.push_back(static_cast<std::int64_t>(rows[first_row[a]].agent_id));
      w.class_ids.push_back(rows[first_row[a]].class_id);
      for (int t = 0; t < kSeqLen; ++t) {
        const TrackRow& row = rows[step_row[a][static_cast<std::size_t>(t)]];
        w.positions.push_back(
            Point2d{round4(row.x) / options.coordinate_divisor, round4(row.y) / options.coordinate_divisor});
      }
    }
    const double step = frames[s + 1] - frames[s];
    for (std::size_t t = 2; t < kSeqLen; ++t) {
      if (frames[s + t] - frames[s + t - 1] != step) {
        ++local.irregular_step_windows;
        break;
      }
    }
    const int n = w.num_agents();
    local.min_agents = local.windows == 0 ? n : std::min(local.min_agents, n);
    local.max_agents = std::max(local.max_agents, n);
    ++local.windows;
    local.agents += static_cast<std::size_t>(n);
    windows.push_back(std::move(w));
  }
  if (stats != nullptr) stats->add(local);
  return windows;
}

SplitData load_split(const std::filesystem::path& dir, const std::string& name, DatasetFormat format,
                     const WindowOptions& options, MalformedPolicy policy) {
  SplitData split;
  split.name = name;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    split.diagnostics.push_back(Diagnostic{dir.string(), 0, "not a directory"});
    return split;
  }
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".txt") paths.push_back(entry.path());
  }
  // The released loaders use os.listdir order (unspecified); we sort by name (docs/models.md).
  std::sort(paths.begin(), paths.end(), [](const auto& a, const auto& b) { return a.filename() < b.filename(); });
  if (paths.empty()) {
    split.diagnostics.push_back(Diagnostic{dir.string(), 0, "no .txt track files"});
    return split;
  }
  split.ok = true;
  for (const auto& path : paths) {
    ReadResult read = read_track_file(path, format, policy);
    split.diagnostics.insert(split.diagnostics.end(), read.diagnostics.begin(), read.diagnostics.end());
    if (!read.ok) {
      split.ok = false;
      return split;
    }
    const std::string file = path.filename().string();
    split.files.push_back(file);
    auto windows = build_windows(read.rows, file, options, &split.stats);
    std::move(windows.begin(), windows.end(), std::back_inserter(split.windows));
  }
  return split;
}

}  // namespace trajmicro::host

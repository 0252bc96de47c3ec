#include "trajmicro/host/dataset.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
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
  // from_chars takes no '+'; one leading '+' is allowed, but not a second sign ("+-1.0").
  if (!field.empty() && field.front() == '+') {
    field.remove_prefix(1);
    if (!field.empty() && (field.front() == '-' || field.front() == '+')) return false;
  }
  if (field.empty()) return false;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || ptr != field.data() + field.size()) return false;
  if (!std::isfinite(value)) return false;
  *out = value;
  return true;
}

// A field quoted in a diagnostic: control bytes (NUL among them, which would end the C string the
// message is printed as) and DEL become \xNN, and a long field is cut to 40 bytes plus "...".
std::string quoted(std::string_view field) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < field.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(field[i]);
    if (c < 0x20 || c == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (field.size() > kMaxShown) out += "...";
  return out + "'";
}

bool is_integral(double v) { return std::nearbyint(v) == v; }
constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53: every integer up to it is a double

double round4(double v) { return numpy_round4(v); }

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

namespace {

// The reader's core, one line at a time, so that a file is read in blocks and only the rows kept
// take memory: a line longer than kMaxTrackLineBytes is rejected without being stored, and only
// the first kMaxKeptLineDiagnostics messages are kept (every malformed line is counted).
class TrackLineParser {
 public:
  TrackLineParser(std::string file_label, DatasetFormat format, MalformedPolicy policy)
      : file_label_(std::move(file_label)),
        format_(format),
        policy_(policy),
        delimiter_(format == DatasetFormat::kEthUcy ? '\t' : ' '),
        expected_columns_(format == DatasetFormat::kEthUcy ? 4 : 5) {
    result_.ok = true;
  }

  // False once a malformed line has stopped the file (MalformedPolicy::kFail).
  bool line(std::string_view raw) {
    ++line_number_;
    const std::string_view text = trim(raw);
    if (text.empty()) return true;
    ++result_.lines_read;
    parse(text);
    return result_.ok;
  }
  bool overlong_line() {
    ++line_number_;
    ++result_.lines_read;
    reject("line longer than " + std::to_string(kMaxTrackLineBytes) + " bytes");
    return result_.ok;
  }
  void fail(std::string message) {
    result_.ok = false;
    result_.diagnostics.push_back(Diagnostic{file_label_, 0, std::move(message)});
  }
  ReadResult take() { return std::move(result_); }

 private:
  void reject(std::string message) {
    if (result_.lines_skipped < kMaxKeptLineDiagnostics) {
      result_.diagnostics.push_back(Diagnostic{file_label_, line_number_, std::move(message)});
    }
    ++result_.lines_skipped;
    if (policy_ == MalformedPolicy::kFail) result_.ok = false;
  }

  void parse(std::string_view line) {
    const auto fields = split(line, delimiter_);
    if (fields.size() != expected_columns_) {
      reject("expected " + std::to_string(expected_columns_) + " columns, found " + std::to_string(fields.size()));
      return;
    }
    double values[4];
    static constexpr const char* kColumnNames[4] = {"frame", "agent id", "x", "y"};
    for (std::size_t c = 0; c < 4; ++c) {
      if (!parse_number(fields[c], &values[c])) {
        reject(std::string("column ") + std::to_string(c + 1) + " (" + kColumnNames[c] +
               ") is not a finite number: " + quoted(trim(fields[c])));
        return;
      }
    }
    if (!is_integral(values[0]) || !is_integral(values[1])) {
      reject("frame and agent id must be integers");
      return;
    }
    if (std::fabs(values[0]) > kMaxExactInteger || std::fabs(values[1]) > kMaxExactInteger) {
      // Beyond 2^53 neighbouring ids share one double, and beyond 2^63 the id does not fit the
      // 64-bit integer it is stored as: refused rather than merged or undefined.
      reject("frame and agent id must be at most 2^53 in magnitude");
      return;
    }
    std::int8_t class_id = kNoClass;
    if (format_ == DatasetFormat::kSdd) {
      const int c = sdd_class_index(trim(fields[4]));
      if (c < 0) {
        reject("unknown SDD class " + quoted(trim(fields[4])));
        return;
      }
      class_id = static_cast<std::int8_t>(c);
    }
    result_.rows.push_back(TrackRow{values[0], values[1], values[2], values[3], class_id});
  }

  std::string file_label_;
  DatasetFormat format_;
  MalformedPolicy policy_;
  char delimiter_;
  std::size_t expected_columns_;
  std::size_t line_number_ = 0;
  ReadResult result_;
};

}  // namespace

ReadResult parse_track_text(std::string_view text, const std::string& file_label, DatasetFormat format,
                            MalformedPolicy policy) {
  TrackLineParser parser(file_label, format, policy);
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    const bool go_on = line.size() > kMaxTrackLineBytes ? parser.overlong_line() : parser.line(line);
    if (!go_on) break;
  }
  return parser.take();
}

ReadResult read_track_file(const std::filesystem::path& path, DatasetFormat format, MalformedPolicy policy) {
  TrackLineParser parser(path.filename().string(), format, policy);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ReadResult failed;
    failed.diagnostics.push_back(Diagnostic{path.string(), 0, "cannot open file"});
    return failed;
  }
  // Blocks in, lines out: `pending` holds the start of a line that spans blocks, at most
  // kMaxTrackLineBytes of it (a longer line is only counted).
  std::vector<char> block(64 * 1024);
  std::string pending;
  bool overlong = false;
  bool go_on = true;
  while (go_on && in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    std::string_view chunk(block.data(), static_cast<std::size_t>(in.gcount()));
    while (go_on && !chunk.empty()) {
      const auto newline = chunk.find('\n');
      const std::string_view piece = chunk.substr(0, newline);
      if (!overlong && pending.size() + piece.size() > kMaxTrackLineBytes) {
        overlong = true;
        pending.clear();
      }
      if (!overlong) pending.append(piece);
      if (newline == std::string_view::npos) break;
      chunk.remove_prefix(newline + 1);
      go_on = overlong ? parser.overlong_line() : parser.line(pending);
      pending.clear();
      overlong = false;
    }
  }
  if (go_on && in.bad()) parser.fail("read error");
  if (go_on && !in.bad() && (overlong || !pending.empty())) {
    if (overlong) {
      parser.overlong_line();
    } else {
      parser.line(pending);
    }
  }
  return parser.take();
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
  std::size_t kept_line_diagnostics = 0;
  for (const auto& path : paths) {
    ReadResult read = read_track_file(path, format, policy);
    for (auto& d : read.diagnostics) {
      if (d.line != 0 && kept_line_diagnostics++ >= kMaxKeptLineDiagnostics) continue;
      split.diagnostics.push_back(std::move(d));
    }
    split.lines_skipped += read.lines_skipped;
    if (!read.ok) {
      split.ok = false;
      return split;
    }
    const std::string file = path.filename().string();
    split.files.push_back(file);
    auto windows = build_windows(read.rows, file, options, &split.stats);
    if (windows.empty()) {
      // Said, not silent: a file can hold many valid rows and still no window (one frame repeated).
      split.diagnostics.push_back(Diagnostic{file, 0,
                                             "yields no window (" + std::to_string(read.rows.size()) +
                                                 " rows kept of " + std::to_string(read.lines_read) +
                                                 " lines; a window needs two or more agents with one row in each of " +
                                                 std::to_string(kSeqLen) + " consecutive frames)"});
    }
    std::move(windows.begin(), windows.end(), std::back_inserter(split.windows));
  }
  return split;
}

double numpy_round4(double v) { return std::nearbyint(v * 10000.0) / 10000.0; }

}  // namespace trajmicro::host

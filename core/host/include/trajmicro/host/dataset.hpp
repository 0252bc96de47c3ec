// Host-only benchmark readers and scene windows (never linked into firmware).
//
// Readers: ETH/UCY (`frame<TAB>agent<TAB>x<TAB>y`, meters) and SDD (`frame agent x y Class`,
// pixels, space separated). A malformed line - wrong column count, a non-numeric or non-finite
// field, an unknown SDD class, a non-integral frame or agent id - is reported with file and line;
// by default the line is skipped (the released loaders drop lines of the wrong width too), with
// MalformedPolicy::kFail the file is rejected. Unreadable files are always an error.
//
// Memory follows the rows kept, not the input: files are read in blocks, a line longer than
// kMaxTrackLineBytes is rejected without being stored, and of the malformed lines only the first
// kMaxKeptLineDiagnostics messages are kept (all are counted in lines_skipped).
//
// Windows follow the field's standard loader (docs/models.md "Data"): unique frame ids sorted
// ascending; for each start s, the 20 consecutive unique frames s..s+19; an agent is kept only if
// it has exactly one row in every one of those frames (an agent with a gap or with a duplicated
// row in the window is dropped from that window and counted); windows with more than one kept
// agent are kept; agents ordered by ascending id. Coordinates are rounded to 4 decimals
// (round-half-even of x * 1e4, as numpy does) and then divided by `coordinate_divisor`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "trajmicro/scene.hpp"

namespace trajmicro::host {

inline constexpr int kSeqLen = kObsLen + kPredLen;

enum class DatasetFormat { kEthUcy, kSdd };
enum class MalformedPolicy { kSkipAndReport, kFail };

inline constexpr std::size_t kMaxTrackLineBytes = 1024;
inline constexpr std::size_t kMaxKeptLineDiagnostics = 20;

struct Diagnostic {
  std::string file;
  std::size_t line = 0;  // 1-based; 0 when the problem is about the whole file
  std::string message;
};

struct TrackRow {
  double frame;
  double agent_id;
  double x;
  double y;
  std::int8_t class_id;  // kNoClass for ETH/UCY
};

struct ReadResult {
  bool ok = false;  // false: file unreadable, or a malformed line under kFail
  std::vector<TrackRow> rows;
  // File-level problems (line 0), then the first kMaxKeptLineDiagnostics malformed lines.
  std::vector<Diagnostic> diagnostics;
  std::size_t lines_read = 0;  // non-empty lines
  std::size_t lines_skipped = 0;
};

// SDD class name -> one-hot index of the published checkpoint (Cart 0 ... Biker 5); -1 if unknown.
int sdd_class_index(std::string_view name);
const char* agent_class_name(int class_index);

ReadResult read_track_file(const std::filesystem::path& path, DatasetFormat format, MalformedPolicy policy);
// Parses text that is laid out like a track file (the reader's core, also used by tests).
ReadResult parse_track_text(std::string_view text, const std::string& file_label, DatasetFormat format,
                            MalformedPolicy policy);

// numpy.round(x, 4): round-half-even of x * 10^4, divided back (the loaders' rounding).
double numpy_round4(double v);

struct Point2d {
  double x;
  double y;
};

struct SceneWindow {
  std::string file;         // file name (no directory)
  std::size_t start_index;  // index of the first frame among the file's sorted unique frames
  double start_frame;       // its frame id
  std::vector<std::int64_t> agent_ids;
  std::vector<std::int8_t> class_ids;  // class of the agent's first row in the window
  std::vector<Point2d> positions;      // agent-major: positions[a * kSeqLen + t], rounded, scaled
  int num_agents() const { return static_cast<int>(agent_ids.size()); }
  Point2d at(int agent, int step) const { return positions[static_cast<std::size_t>(agent * kSeqLen + step)]; }
};

struct WindowStats {
  std::size_t windows = 0;
  std::size_t agents = 0;
  int max_agents = 0;
  int min_agents = 0;
  // Agent-window pairs dropped because the agent's first and last rows span the 20 frames but it
  // misses a frame in between, or has two rows in one frame.
  std::size_t dropped_for_gap = 0;
  std::size_t dropped_for_duplicate = 0;
  // Kept windows whose 20 frame ids are not equally spaced: the recording has no row at all for
  // some frame ids, and the standard loader's window (20 consecutive *unique* frames) spans the
  // hole, so its steps are not all 0.4 s apart. Counted, not dropped, to match the released loader.
  std::size_t irregular_step_windows = 0;
  void add(const WindowStats& other);
};

struct WindowOptions {
  double coordinate_divisor = 1.0;  // 10 for SDD under the published protocol
};

std::vector<SceneWindow> build_windows(const std::vector<TrackRow>& rows, const std::string& file,
                                       const WindowOptions& options, WindowStats* stats);

struct SplitData {
  std::string name;
  std::vector<std::string> files;  // sorted by name: the enumeration order of the windows
  std::vector<SceneWindow> windows;
  // Every file-level message (line 0: unreadable, or a file that yields no window), and the first
  // kMaxKeptLineDiagnostics malformed lines of the split.
  std::vector<Diagnostic> diagnostics;
  std::size_t lines_skipped = 0;  // malformed lines of all files
  WindowStats stats;
  bool ok = false;
};

// Reads every *.txt file of `dir` in name order and builds its windows. A readable file that
// yields no window is reported (line 0) but is not an error: the split is, when none yields any.
SplitData load_split(const std::filesystem::path& dir, const std::string& name, DatasetFormat format,
                     const WindowOptions& options, MalformedPolicy policy);

}  // namespace trajmicro::host

// Readers and window building on hand-written text; every malformed-line class is reported with
// file and line, skipped or fatal as the policy says, and never crashes.
#include "trajmicro/host/dataset.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/alloc_guard.hpp"

namespace trajmicro::host {
namespace {

// rows for `frames` consecutive frames (ids 0, 10, ...) of agents [first, last], moving in x.
std::string eth_rows(int frames, int first_agent, int last_agent, int frame_offset = 0) {
  std::string text;
  for (int f = frame_offset; f < frame_offset + frames; ++f) {
    for (int a = first_agent; a <= last_agent; ++a) {
      text += std::to_string(f * 10) + ".0\t" + std::to_string(a) + ".0\t" + std::to_string(0.1 * f + a) + "\t" +
              std::to_string(-0.2 * a) + "\n";
    }
  }
  return text;
}

TEST(ReadTracks, ParsesEthUcyLines) {
  const ReadResult r = parse_track_text("780.0\t1.0\t8.46\t3.59\n790\t1\t9.57\t3.79\r\n\n", "eth.txt",
                                        DatasetFormat::kEthUcy, MalformedPolicy::kFail);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.lines_read, 2u);
  EXPECT_DOUBLE_EQ(r.rows[1].frame, 790.0);
  EXPECT_DOUBLE_EQ(r.rows[1].y, 3.79);
  EXPECT_EQ(r.rows[0].class_id, kNoClass);
}

TEST(ReadTracks, ParsesSddClasses) {
  const ReadResult r = parse_track_text("364 2.0 1505.0 967.0 Biker\n364 3 1.0 2.0 Cart\n", "sdd.txt",
                                        DatasetFormat::kSdd, MalformedPolicy::kFail);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].class_id, static_cast<std::int8_t>(AgentClass::kBiker));
  EXPECT_EQ(r.rows[1].class_id, static_cast<std::int8_t>(AgentClass::kCart));
  EXPECT_EQ(sdd_class_index("Pedestrian"), 4);
  EXPECT_EQ(sdd_class_index("Truck"), -1);
}

struct MalformedCase {
  const char* line;
  DatasetFormat format;
  const char* expected_message_part;
};

TEST(ReadTracks, ReportsEveryMalformedLineClassWithFileAndLine) {
  const MalformedCase cases[] = {
      {"10\t1\t2.0", DatasetFormat::kEthUcy, "expected 4 columns, found 3"},
      {"10\t1\t2.0\t3.0\t4.0", DatasetFormat::kEthUcy, "expected 4 columns, found 5"},
      {"10 1 2.0 3.0", DatasetFormat::kEthUcy, "expected 4 columns, found 1"},
      {"10\t1\tabc\t3.0", DatasetFormat::kEthUcy, "column 3 (x) is not a finite number: 'abc'"},
      {"10\t1\t2.0\t3.0x", DatasetFormat::kEthUcy, "column 4 (y) is not a finite number"},
      {"10\t1\tnan\t3.0", DatasetFormat::kEthUcy, "column 3 (x) is not a finite number"},
      {"10\t1\t2.0\tinf", DatasetFormat::kEthUcy, "column 4 (y) is not a finite number"},
      {"10\t\t2.0\t3.0", DatasetFormat::kEthUcy, "column 2 (agent id) is not a finite number: ''"},
      {"-\t1\t2.0\t3.0", DatasetFormat::kEthUcy, "column 1 (frame) is not a finite number"},
      {"10.5\t1\t2.0\t3.0", DatasetFormat::kEthUcy, "frame and agent id must be integers"},
      {"10\t1e300\t2.0\t3.0", DatasetFormat::kEthUcy, "at most 2^53 in magnitude"},
      {"10\t1e19\t2.0\t3.0", DatasetFormat::kEthUcy, "at most 2^53 in magnitude"},
      {"1e17\t1\t2.0\t3.0", DatasetFormat::kEthUcy, "at most 2^53 in magnitude"},
      {"10 1 2.0 3.0 Truck", DatasetFormat::kSdd, "unknown SDD class 'Truck'"},
      {"10 1 2.0 3.0", DatasetFormat::kSdd, "expected 5 columns, found 4"},
      {"10  1 2.0 3.0 Biker", DatasetFormat::kSdd, "expected 5 columns, found 6"},
      {"10 x 2.0 3.0 Biker", DatasetFormat::kSdd, "column 2 (agent id) is not a finite number"},
      // Issue 15: a second sign was once accepted ("+-1.0" read as -1.0).
      {"10\t1\t+-1.0\t3.0", DatasetFormat::kEthUcy, "column 3 (x) is not a finite number: '+-1.0'"},
      {"10\t1\t2.0\t++3.0", DatasetFormat::kEthUcy, "column 4 (y) is not a finite number"},
      // A control byte is shown, not cut at: NUL once ended the message.
      {"10\t1\t2.0\t3\x01", DatasetFormat::kEthUcy, "is not a finite number: '3\\x01'"},
  };
  for (const auto& c : cases) {
    const std::string good = c.format == DatasetFormat::kSdd ? "0 1 1.0 1.0 Car\n" : "0\t1\t1.0\t1.0\n";
    const std::string text = good + c.line + "\n" + good;
    const ReadResult skip = parse_track_text(text, "f.txt", c.format, MalformedPolicy::kSkipAndReport);
    EXPECT_TRUE(skip.ok) << c.line;
    EXPECT_EQ(skip.rows.size(), 2u) << c.line;
    EXPECT_EQ(skip.lines_skipped, 1u) << c.line;
    ASSERT_EQ(skip.diagnostics.size(), 1u) << c.line;
    EXPECT_EQ(skip.diagnostics[0].file, "f.txt");
    EXPECT_EQ(skip.diagnostics[0].line, 2u) << c.line;
    EXPECT_NE(skip.diagnostics[0].message.find(c.expected_message_part), std::string::npos)
        << c.line << " -> " << skip.diagnostics[0].message;

    const ReadResult fail = parse_track_text(text, "f.txt", c.format, MalformedPolicy::kFail);
    EXPECT_FALSE(fail.ok) << c.line;
    EXPECT_EQ(fail.diagnostics.size(), 1u) << c.line;
  }
}

TEST(ReadTracks, AcceptsOneLeadingPlus) {
  const ReadResult r =
      parse_track_text("+10\t+1\t+2.5\t-3.0\n", "f.txt", DatasetFormat::kEthUcy, MalformedPolicy::kFail);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(r.rows[0].x, 2.5);
}

TEST(ReadTracks, NulByteIsShownInTheMessage) {
  const std::string line = std::string("10\t1\t2.0\t3") + '\0' + "7\n";
  const ReadResult r = parse_track_text(line, "f.txt", DatasetFormat::kEthUcy, MalformedPolicy::kSkipAndReport);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_NE(r.diagnostics[0].message.find("'3\\x007'"), std::string::npos) << r.diagnostics[0].message;
  EXPECT_EQ(r.diagnostics[0].message.find('\0'), std::string::npos);
}

TEST(ReadTracks, KeepsTheFirstDiagnosticsAndCountsTheRest) {
  std::string text = "0\t1\t1.0\t1.0\n";
  for (int i = 0; i < 1000; ++i) text += "garbage\n";
  text += std::string(kMaxTrackLineBytes + 1, '7') + "\n1\t1\t1.0\t1.0\n";
  const ReadResult r = parse_track_text(text, "f.txt", DatasetFormat::kEthUcy, MalformedPolicy::kSkipAndReport);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.lines_skipped, 1001u);
  EXPECT_EQ(r.lines_read, 1003u);
  ASSERT_EQ(r.diagnostics.size(), kMaxKeptLineDiagnostics);
  EXPECT_EQ(r.diagnostics.front().line, 2u);
  EXPECT_EQ(r.diagnostics.back().line, 1 + kMaxKeptLineDiagnostics);
}

// A temporary track file, removed at the end of the test.
struct TempTrackFile {
  std::filesystem::path path;
  explicit TempTrackFile(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             (name + "_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + ".txt")) {}
  ~TempTrackFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

// Issue 15: 200 MB of bad lines once took 6 GB (every diagnostic kept, the file read whole). The
// reader's heap now follows the rows kept: 8 MB of garbage lines and a 4 MB line without an end
// take a small fraction of the file.
TEST(ReadTracks, FileReaderMemoryFollowsTheRowsKept) {
  if (!test::malloc_family_trapped()) GTEST_SKIP() << "heap bytes are counted outside ASan builds only";
  TempTrackFile file("trajmicro_garbage");
  {
    std::ofstream out(file.path, std::ios::binary);
    out << "0\t1\t1.0\t1.0\n";
    const std::string garbage = "garbage\n";
    for (int i = 0; i < 1 << 20; ++i) out << garbage;
    out << "1\t1\t1.0\t1.0\n" << std::string(4 << 20, '9');
  }
  ReadResult r;
  std::size_t peak = 0;
  {
    test::HeapPeakScope heap;
    r = read_track_file(file.path, DatasetFormat::kEthUcy, MalformedPolicy::kSkipAndReport);
    peak = heap.peak_bytes();
  }
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.lines_skipped, (1u << 20) + 1u);
  EXPECT_EQ(r.diagnostics.size(), kMaxKeptLineDiagnostics);
  EXPECT_NE(r.diagnostics.back().message.find("expected 4 columns"), std::string::npos);
  EXPECT_LT(peak, 512u * 1024u) << "heap peak while reading 12 MB of bad input";
}

TEST(ReadTracks, FileReaderMatchesTheTextParser) {
  TempTrackFile file("trajmicro_blocks");
  // Lines that straddle the reader's 64 KiB blocks, a CRLF, a blank line, no final newline.
  std::string text;
  for (int i = 0; i < 9000; ++i) {
    text += std::to_string(i) + "\t" + std::to_string(i % 7) + "\t" + std::to_string(0.25 * i) +
            (i % 5 == 0 ? "\t1.5\r\n" : "\t-2\n");
    if (i % 1000 == 0) text += "\n";
    if (i % 777 == 0) text += "bad line\n";
  }
  text += "9000\t1\t2\t3";
  {
    std::ofstream out(file.path, std::ios::binary);
    out << text;
  }
  const ReadResult from_file = read_track_file(file.path, DatasetFormat::kEthUcy, MalformedPolicy::kSkipAndReport);
  const ReadResult from_text =
      parse_track_text(text, file.path.filename().string(), DatasetFormat::kEthUcy, MalformedPolicy::kSkipAndReport);
  ASSERT_EQ(from_file.rows.size(), 9001u);
  ASSERT_EQ(from_file.rows.size(), from_text.rows.size());
  for (std::size_t i = 0; i < from_file.rows.size(); ++i) {
    EXPECT_EQ(from_file.rows[i].frame, from_text.rows[i].frame);
    EXPECT_EQ(from_file.rows[i].x, from_text.rows[i].x);
    EXPECT_EQ(from_file.rows[i].y, from_text.rows[i].y);
  }
  EXPECT_EQ(from_file.lines_read, from_text.lines_read);
  EXPECT_EQ(from_file.lines_skipped, from_text.lines_skipped);
  ASSERT_EQ(from_file.diagnostics.size(), from_text.diagnostics.size());
  for (std::size_t i = 0; i < from_file.diagnostics.size(); ++i) {
    EXPECT_EQ(from_file.diagnostics[i].line, from_text.diagnostics[i].line);
  }
}

TEST(ReadTracks, MissingFileIsAnErrorNotACrash) {
  const ReadResult r =
      read_track_file("/nonexistent/trajmicro/none.txt", DatasetFormat::kEthUcy, MalformedPolicy::kSkipAndReport);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].line, 0u);
}

TEST(ReadTracks, BinaryGarbageDoesNotCrash) {
  std::string junk;
  for (int i = 0; i < 4096; ++i) junk.push_back(static_cast<char>((i * 131 + 7) & 0xff));
  const ReadResult r = parse_track_text(junk, "junk.bin", DatasetFormat::kSdd, MalformedPolicy::kSkipAndReport);
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.rows.empty());
  EXPECT_EQ(r.lines_skipped, r.lines_read);
}

std::vector<SceneWindow> windows_of(const std::string& text, WindowStats* stats,
                                    DatasetFormat format = DatasetFormat::kEthUcy, double divisor = 1.0) {
  const ReadResult r = parse_track_text(text, "t.txt", format, MalformedPolicy::kFail);
  EXPECT_TRUE(r.ok);
  WindowOptions options;
  options.coordinate_divisor = divisor;
  return build_windows(r.rows, "t.txt", options, stats);
}

TEST(Windows, SlidesOneFrameAndKeepsFullTracks) {
  WindowStats stats;
  const auto w = windows_of(eth_rows(25, 1, 3), &stats);
  ASSERT_EQ(w.size(), 6u);  // starts 0..5
  EXPECT_EQ(stats.windows, 6u);
  EXPECT_EQ(stats.agents, 18u);
  EXPECT_EQ(w[2].start_index, 2u);
  EXPECT_DOUBLE_EQ(w[2].start_frame, 20.0);
  EXPECT_EQ(w[2].num_agents(), 3);
  EXPECT_DOUBLE_EQ(w[2].at(1, 0).x, 0.1 * 2 + 2);
  EXPECT_DOUBLE_EQ(w[2].at(1, 19).x, 0.1 * 21 + 2);
}

TEST(Windows, NeedsMoreThanOneAgent) {
  WindowStats stats;
  EXPECT_TRUE(windows_of(eth_rows(30, 1, 1), &stats).empty());
  EXPECT_TRUE(windows_of(eth_rows(19, 1, 4), &stats).empty());  // too short for any window
}

TEST(Windows, OrdersAgentsByIdAndTakesClassFromFirstRow) {
  // Agents appear in the file in order 9, 2, 5; agent 5 changes class mid-window.
  std::string text;
  for (int f = 0; f < 20; ++f) {
    text += std::to_string(f) + " 9 1 1 Car\n";
    text += std::to_string(f) + " 2 2 2 Pedestrian\n";
    text += std::to_string(f) + " 5 3 3 " + (f < 3 ? "Biker" : "Skater") + "\n";
  }
  WindowStats stats;
  const auto w = windows_of(text, &stats, DatasetFormat::kSdd, 10.0);
  ASSERT_EQ(w.size(), 1u);
  ASSERT_EQ(w[0].num_agents(), 3);
  EXPECT_EQ(w[0].agent_ids, (std::vector<std::int64_t>{2, 5, 9}));
  EXPECT_EQ(w[0].class_ids[1], static_cast<std::int8_t>(AgentClass::kBiker));
  EXPECT_DOUBLE_EQ(w[0].at(0, 0).x, 0.2);  // divided by 10
}

TEST(Windows, DropsAgentWithGapAndCountsIt) {
  // Agent 2 is missing frame index 7 but spans the window: dropped, counted as a gap.
  std::string text;
  for (int f = 0; f < 20; ++f) {
    for (int a = 1; a <= 3; ++a) {
      if (a == 2 && f == 7) continue;
      text += std::to_string(f) + "\t" + std::to_string(a) + "\t1.0\t2.0\n";
    }
  }
  WindowStats stats;
  const auto w = windows_of(text, &stats);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].agent_ids, (std::vector<std::int64_t>{1, 3}));
  EXPECT_EQ(stats.dropped_for_gap, 1u);
}

TEST(Windows, DropsAgentWithDuplicatedRowInAFrame) {
  std::string text = eth_rows(20, 1, 3);
  text += "50.0\t2.0\t9.0\t9.0\n";  // a second row for agent 2 in frame 50
  WindowStats stats;
  const auto w = windows_of(text, &stats);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].agent_ids, (std::vector<std::int64_t>{1, 3}));
  EXPECT_EQ(stats.dropped_for_duplicate, 1u);
}

TEST(Windows, RoundsToFourDecimalsHalfEven) {
  std::string text;
  for (int f = 0; f < 20; ++f) {
    text += std::to_string(f) + "\t1\t0.123456\t-2.00005\n";
    text += std::to_string(f) + "\t2\t1.00015\t0\n";
  }
  WindowStats stats;
  const auto w = windows_of(text, &stats);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_DOUBLE_EQ(w[0].at(0, 0).x, 0.1235);
  // -2.00005 * 1e4 is exactly -20000.5 in binary: a tie, rounded to even as numpy.rint does;
  // 1.00015 * 1e4 is 10001.500000000002: rounds up.
  EXPECT_DOUBLE_EQ(w[0].at(0, 0).y, -2.0);
  EXPECT_DOUBLE_EQ(w[0].at(1, 0).x, 1.0002);
}

TEST(Windows, FramesAreUniqueSortedIdsNotFileOrder) {
  // The file lists frames backwards; windows still run over ascending frame ids.
  const std::string forward = eth_rows(21, 1, 2);
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < forward.size()) {
    const auto end = forward.find('\n', start);
    lines.push_back(forward.substr(start, end - start + 1));
    start = end + 1;
  }
  std::string backward;
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) backward += *it;
  WindowStats stats;
  const auto w = windows_of(backward, &stats);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_DOUBLE_EQ(w[1].start_frame, 10.0);
  EXPECT_DOUBLE_EQ(w[1].at(0, 0).x, 0.1 * 1 + 1);
}

TEST(Windows, WindowAcrossAHoleInFrameIdsIsKeptAndCounted) {
  // Frame ids 0..90 and 200..300 (step 10): no row for 100..190. The 20 unique frames of the one
  // window span the hole, as in the released loader; the window is counted as irregular.
  std::string text;
  for (int k = 0; k < 21; ++k) {
    const int frame = k < 10 ? 10 * k : 200 + 10 * (k - 10);
    for (int a = 1; a <= 2; ++a) text += std::to_string(frame) + "\t" + std::to_string(a) + "\t1\t1\n";
  }
  WindowStats stats;
  const auto w = windows_of(text, &stats);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(stats.irregular_step_windows, 2u);
  WindowStats regular;
  windows_of(eth_rows(21, 1, 2), &regular);
  EXPECT_EQ(regular.irregular_step_windows, 0u);
}

TEST(Windows, ShippedSyntheticScenes) {
  const SplitData d = load_split(TRAJMICRO_SOURCE_DIR "/tests/data/synthetic/test", "synthetic", DatasetFormat::kEthUcy,
                                 WindowOptions{}, MalformedPolicy::kFail);
  ASSERT_TRUE(d.ok);
  // Counts derived from the generator's construction (scripts/make_synthetic_scenes.py).
  EXPECT_EQ(d.stats.windows, 21u);
  EXPECT_EQ(d.stats.agents, 91u);
  EXPECT_EQ(d.stats.max_agents, 5);
  EXPECT_EQ(d.stats.min_agents, 4);
}

// Issue 15: 200 MB of one valid line repeated gave 0 windows and no word. A file that yields no
// window is now named, while the split still loads its other files.
TEST(Windows, LoadSplitNamesAFileWithoutWindows) {
  const SplitData d = load_split(TRAJMICRO_SOURCE_DIR "/tests/data/no_windows/test", "no_windows",
                                 DatasetFormat::kEthUcy, WindowOptions{}, MalformedPolicy::kFail);
  EXPECT_TRUE(d.ok);
  EXPECT_TRUE(d.windows.empty());
  ASSERT_EQ(d.diagnostics.size(), 1u);
  EXPECT_EQ(d.diagnostics[0].file, "short.txt");
  EXPECT_EQ(d.diagnostics[0].line, 0u);
  EXPECT_NE(d.diagnostics[0].message.find("yields no window"), std::string::npos) << d.diagnostics[0].message;
}

TEST(Windows, LoadSplitReportsMissingDirectory) {
  const SplitData d =
      load_split("/nonexistent/trajmicro", "x", DatasetFormat::kEthUcy, WindowOptions{}, MalformedPolicy::kFail);
  EXPECT_FALSE(d.ok);
  ASSERT_FALSE(d.diagnostics.empty());
}

}  // namespace
}  // namespace trajmicro::host

// libFuzzer harness: the track-file reader through windowing and the scene the harness builds.
// The first byte picks the format (ETH/UCY or SDD), the policy and the coordinate divisor; the rest
// is the file's text. Checked: no crash or sanitizer report; at most kMaxKeptLineDiagnostics line
// messages, every malformed line counted; every window's agents unique and ascending, its
// positions finite; window_to_scene then validate_scene accept or refuse without harm.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "trajmicro/host/dataset.hpp"
#include "trajmicro/host/evaluate.hpp"
#include "trajmicro/metrics.hpp"
#include "trajmicro/validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trajmicro;
  using namespace trajmicro::host;
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  const auto format = (mode & 1) ? DatasetFormat::kSdd : DatasetFormat::kEthUcy;
  const auto policy = (mode & 2) ? MalformedPolicy::kFail : MalformedPolicy::kSkipAndReport;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  const ReadResult read = parse_track_text(text, "fuzz.txt", format, policy);
  std::size_t line_messages = 0;
  for (const auto& d : read.diagnostics) line_messages += d.line != 0 ? 1 : 0;
  TRAJMICRO_FUZZ_CHECK(line_messages <= kMaxKeptLineDiagnostics);
  TRAJMICRO_FUZZ_CHECK(line_messages <= read.lines_skipped);
  TRAJMICRO_FUZZ_CHECK(read.lines_skipped <= read.lines_read);
  if (!read.ok) return 0;
  WindowOptions options;
  options.coordinate_divisor = (mode & 4) ? 10.0 : 1.0;
  WindowStats stats;
  const auto windows = build_windows(read.rows, "fuzz.txt", options, &stats);
  TRAJMICRO_FUZZ_CHECK(stats.windows == windows.size());
  static auto scene = std::make_unique<HostScene>();
  static auto truth = std::make_unique<HostTruth>();
  for (const auto& w : windows) {
    TRAJMICRO_FUZZ_CHECK(w.num_agents() >= 2);
    for (int a = 1; a < w.num_agents(); ++a) TRAJMICRO_FUZZ_CHECK(w.agent_ids[a - 1] < w.agent_ids[a]);
    for (const auto& p : w.positions) TRAJMICRO_FUZZ_CHECK(std::isfinite(p.x) && std::isfinite(p.y));
    if (window_to_scene(w, *scene, *truth) == Status::kOk) {
      (void)validate_scene(*scene);
      (void)validate_truth(*truth);
    }
  }
  return 0;
}

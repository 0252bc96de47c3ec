// Streaming input: tracker updates in, model scenes out (docs/streaming.md has the policies).
//
// A perception stack reports tracks at its own rate, with its own ids and in map coordinates; the
// models want each agent's last kObsLen positions 0.4 s apart, in small float coordinates.
// TrackBuffer<MaxTracks> sits between the two: it takes one update at a time (a timestamp and the
// detections of that instant), resamples every track onto a fixed time grid by linear
// interpolation between consecutive detections, and on request builds the Scene of the tracks that
// have a complete history at the grid's latest instant, relative to a local origin, with the
// tracker's ids beside it. Fixed capacity, no heap; positions and times are doubles until the
// scene, so no float ever holds a map-sized coordinate.
#pragma once

#include <cstdint>

#include "trajmicro/scene.hpp"
#include "trajmicro/status.hpp"

namespace trajmicro {

// |x| or |y| of a detection above this (caller units) is refused: UTM coordinates are below 1e7 m.
inline constexpr double kMaxWorldCoordinate = 1.0e9;
// The scene origin is a multiple of this (caller units), so translating every input by a multiple
// of it translates the origin by exactly as much (docs/streaming.md, "Coordinates").
inline constexpr double kOriginQuantum = 64.0;
// A timestamp this fraction of a step from a grid instant counts as on it (0.4 s steps: 40 us), so
// decimal timestamps (1.2 s is not 3 x 0.4 s in binary) land where they are meant to.
inline constexpr double kGridTolerance = 1.0e-4;

// The C API's structs (c_api.h), so that C firmware and C++ share the buffer's state as it is.
// Detection{track_id, x, y, class_id}: one tracked object at one update, in the caller's
// coordinates; class_id 0 .. kNumAgentClasses - 1 or kNoClass.
using Detection = ::trajmicro_detection;
using WorldPoint = ::trajmicro_world_point;
// step_seconds (the model's observation step), grace_seconds (a track unseen for longer is
// evicted), max_fill_seconds (a gap up to this is filled linearly, a longer one restarts the
// track's history), coordinate_divisor (model units = caller units / this; our SDD models: 10).
using StreamConfig = ::trajmicro_stream_config;
inline constexpr StreamConfig kDefaultStreamConfig{0.4, 1.2, 1.2, 1.0};
// What one update did (applied, non_finite, out_of_range, invalid_class, refused_full, started,
// restarted, evicted: c_api.h). Detections refused one by one leave their track as if unseen at
// that instant.
using UpdateReport = ::trajmicro_update_report;

// A scene for a generated model, with what maps it back to the tracker's world.
template <int MaxAgents>
struct StreamScene {
  Scene<MaxAgents> scene;              // agent_ids are buffer slots; track_ids are the tracker's
  std::uint64_t track_ids[MaxAgents];  // track_ids[i]: the tracker id of scene row i
  WorldPoint origin{0.0, 0.0};         // caller coordinates of the model's (0, 0)
  double divisor = 1.0;                // caller units per model unit
  double time = 0.0;                   // the timestamp of observed step kObsLen - 1
  std::int64_t step = 0;               // its grid index (0: the first update), e.g. for a SampleKey's window
  double step_seconds = 0.4;
  int omitted = 0;  // tracks with a complete history left out (beyond MaxAgents)

  // A model-coordinate point (a sample, a goal) in the caller's coordinates.
  WorldPoint to_world(Point p) const {
    return WorldPoint{origin.x + divisor * static_cast<double>(p.x), origin.y + divisor * static_cast<double>(p.y)};
  }
  // The timestamp of predicted step `future_step` (0 .. kPredLen - 1).
  double future_time(int future_step) const { return time + step_seconds * static_cast<double>(future_step + 1); }
};

namespace stream {

// One track's state (TrackSlot{} is a free slot). Samples are kept for grid steps
// [first_step, end_step), the newest kObsLen of them in x/y at step % kObsLen; last_* is its newest
// detection.
using TrackSlot = ::trajmicro_track_slot;
// grid_origin: the first update's timestamp (grid instant k is grid_origin + k step); current_step:
// the newest grid instant at or before last_update.
using BufferState = ::trajmicro_tracks_state;

Status check_config(const StreamConfig& config);
// Every slot free, the grid not started, `config` taken (checked by the caller).
void reset(BufferState& state, TrackSlot* slots, int capacity, const StreamConfig& config);
Status update(BufferState& state, TrackSlot* slots, int capacity, double time, const Detection* detections, int count,
              UpdateReport* report);
int count_live(const TrackSlot* slots, int capacity);
double step_time(const BufferState& state, std::int64_t step);
// The slots of the tracks with samples at the kObsLen newest grid instants, longest tracked first
// (ties: lower tracker id first), at most max_agents of them into order; *complete: how many such
// tracks there are.
int select_scene(const BufferState& state, const TrackSlot* slots, int capacity, int max_agents, int* order,
                 int* complete);
// Scene rows 0 .. count - 1 from the slots in order, relative to the returned origin.
WorldPoint fill_scene(const BufferState& state, const TrackSlot* slots, const int* order, int count,
                      Point (*positions)[kObsLen], std::uint8_t* observed_mask, std::int32_t* agent_ids,
                      std::int8_t* class_ids, std::uint64_t* track_ids);

}  // namespace stream

template <int MaxTracks>
class TrackBuffer {
 public:
  static_assert(MaxTracks >= 1, "a track buffer holds at least one track");
  static constexpr int kMaxTracks = MaxTracks;

  // Forgets every track and takes `config` (kInvalidArgument, nothing changed, if a duration is
  // not finite and positive - grace and fill may be 0 - or the divisor is not finite and positive).
  Status reset(const StreamConfig& config = kDefaultStreamConfig) {
    const Status status = stream::check_config(config);
    if (status != Status::kOk) return status;
    stream::reset(state_, slots_, MaxTracks, config);
    return Status::kOk;
  }

  // One tracker update: every detection of instant `time` (seconds, any epoch). Refused whole,
  // state unchanged: time not finite -> kNonFiniteInput; time not after the previous update ->
  // kStaleUpdate; detections null with count > 0, or count < 0 -> kInvalidArgument; a track id
  // twice -> kDuplicateAgentId. Otherwise kOk, and `report` (may be null) says what happened to
  // each detection.
  Status update(double time, const Detection* detections, int count, UpdateReport* report = nullptr) {
    return stream::update(state_, slots_, MaxTracks, time, detections, count, report);
  }

  // The scene at the newest grid instant: every track with samples at its kObsLen newest instants,
  // longest tracked first, at most MaxAgents (out.omitted says how many more there were). kNoAgents
  // (out untouched) if none has.
  template <int MaxAgents>
  Status scene(StreamScene<MaxAgents>& out) const {
    int order[MaxAgents];
    int complete = 0;
    const int num_agents = stream::select_scene(state_, slots_, MaxTracks, MaxAgents, order, &complete);
    if (num_agents == 0) return Status::kNoAgents;
    out.scene.num_agents = num_agents;
    out.origin = stream::fill_scene(state_, slots_, order, num_agents, out.scene.positions, out.scene.observed_mask,
                                    out.scene.agent_ids, out.scene.class_ids, out.track_ids);
    out.divisor = state_.config.coordinate_divisor;
    out.step_seconds = state_.config.step_seconds;
    out.time = stream::step_time(state_, state_.current_step);
    out.step = state_.current_step;
    out.omitted = complete - num_agents;
    return Status::kOk;
  }

  int live_tracks() const { return stream::count_live(slots_, MaxTracks); }
  const StreamConfig& config() const { return state_.config; }

 private:
  stream::BufferState state_{kDefaultStreamConfig, 0.0, 0.0, 0, 0};
  stream::TrackSlot slots_[MaxTracks] = {};
};

}  // namespace trajmicro

#include "trajmicro/status.hpp"

#include "trajmicro/c_api.h"

namespace trajmicro {

const char* status_name(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kNoAgents: return "no_agents";
    case Status::kTooManyAgents: return "too_many_agents";
    case Status::kNonFiniteInput: return "non_finite_input";
    case Status::kCoordinateOutOfRange: return "coordinate_out_of_range";
    case Status::kTrackGap: return "track_gap";
    case Status::kDuplicateAgentId: return "duplicate_agent_id";
    case Status::kInvalidClassId: return "invalid_class_id";
    case Status::kInvalidArgument: return "invalid_argument";
    case Status::kMisalignedBuffer: return "misaligned_buffer";
    case Status::kOutsideModelRange: return "outside_model_range";
    case Status::kStaleUpdate: return "stale_update";
  }
  return "unknown";
}

}  // namespace trajmicro

// The C codes are the C++ ones, value for value.
static_assert(TRAJMICRO_OK == static_cast<int>(trajmicro::Status::kOk) &&
                  TRAJMICRO_NO_AGENTS == static_cast<int>(trajmicro::Status::kNoAgents) &&
                  TRAJMICRO_TOO_MANY_AGENTS == static_cast<int>(trajmicro::Status::kTooManyAgents) &&
                  TRAJMICRO_NON_FINITE_INPUT == static_cast<int>(trajmicro::Status::kNonFiniteInput) &&
                  TRAJMICRO_COORDINATE_OUT_OF_RANGE == static_cast<int>(trajmicro::Status::kCoordinateOutOfRange) &&
                  TRAJMICRO_TRACK_GAP == static_cast<int>(trajmicro::Status::kTrackGap) &&
                  TRAJMICRO_DUPLICATE_AGENT_ID == static_cast<int>(trajmicro::Status::kDuplicateAgentId) &&
                  TRAJMICRO_INVALID_CLASS_ID == static_cast<int>(trajmicro::Status::kInvalidClassId) &&
                  TRAJMICRO_INVALID_ARGUMENT == static_cast<int>(trajmicro::Status::kInvalidArgument) &&
                  TRAJMICRO_MISALIGNED_BUFFER == static_cast<int>(trajmicro::Status::kMisalignedBuffer) &&
                  TRAJMICRO_OUTSIDE_MODEL_RANGE == static_cast<int>(trajmicro::Status::kOutsideModelRange) &&
                  TRAJMICRO_STALE_UPDATE == static_cast<int>(trajmicro::Status::kStaleUpdate),
              "c_api.h and status.hpp disagree");

extern "C" const char* trajmicro_status_name(trajmicro_status status) {
  // A C caller may pass any int; the cast below would wrap values above 255 onto real codes.
  const int code = static_cast<int>(status);
  if (code < TRAJMICRO_OK || code > TRAJMICRO_STALE_UPDATE) return "unknown";
  return trajmicro::status_name(static_cast<trajmicro::Status>(code));
}

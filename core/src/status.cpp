#include "trajmicro/status.hpp"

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
  }
  return "unknown";
}

}  // namespace trajmicro

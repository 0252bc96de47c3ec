// Status codes returned by every trajmicro entry point. Nothing in core, kernels or generated code
// throws or aborts: a bad input is reported here and the outputs are left as documented per call.
#pragma once

#include <cstdint>

namespace trajmicro {

enum class Status : std::uint8_t {
  kOk = 0,
  kNoAgents,              // scene.num_agents == 0
  kTooManyAgents,         // scene.num_agents > the compile-time capacity
  kNonFiniteInput,        // a NaN or +-Inf coordinate among the live agents
  kCoordinateOutOfRange,  // |x| or |y| above kMaxAbsCoordinate
  kTrackGap,              // a live agent misses one of the T observed steps
  kDuplicateAgentId,      // two live agents carry the same id
  kInvalidClassId,        // class id outside [0, kNumAgentClasses) and not kNoClass
  kInvalidArgument,       // a size or option outside its documented range (e.g. samples > capacity)
  kMisalignedBuffer,      // a workspace not 16-byte aligned, or a scene / prediction not at its type's alignment
  kOutsideModelRange,     // an observed step longer than the model's trained range (its kMaxStepDisplacement)
  kStaleUpdate,           // a tracker update whose timestamp is not after the previous one (track_buffer.hpp)
};

// A short, static, human-readable name (no allocation); "unknown" for values outside the enum.
const char* status_name(Status status);

}  // namespace trajmicro

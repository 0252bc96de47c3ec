// Marks for scripts/target_profile.py, which runs an image under QEMU's execution trace and gives
// each executed instruction to the function it ran in: a mark is an empty function whose only
// purpose is to be seen entered in that trace. A generated model compiled with
// TRAJMICRO_OP_HOOKS="profile_marks.hpp" enters op_mark_begin<op> and op_mark_end<op> around each op,
// so the profile also splits by op. noipa: never inlined, cloned or folded into one another.
#pragma once

namespace trajmicro::target {

// Everything between these two is one profiled segment.
__attribute__((noipa)) inline void profile_segment_begin() {}
__attribute__((noipa)) inline void profile_segment_end() {}

template <int kOp>
__attribute__((noipa)) void op_mark_begin() {}
template <int kOp>
__attribute__((noipa)) void op_mark_end() {}

}  // namespace trajmicro::target

#define TRAJMICRO_OP_BEGIN(op) ::trajmicro::target::op_mark_begin<op>()
#define TRAJMICRO_OP_END(op) ::trajmicro::target::op_mark_end<op>()

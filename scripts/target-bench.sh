#!/usr/bin/env bash
# Instruction counts per call on the bare-metal targets: builds the cortex-m4f, cortex-m7,
# cortex-m55 and aarch64-virt presets (or those named) and runs bench/target's image on its QEMU board with
# -icount shift=0, which makes the counts exact and repeatable (bench/target/instruction_counter.hpp).
# Usage: scripts/target-bench.sh [cortex-m4f] [cortex-m7] [cortex-m55] [aarch64-virt]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/board-test.sh
run_board_test trajmicro_target_bench '^target\.instruction_counter$' "$@"

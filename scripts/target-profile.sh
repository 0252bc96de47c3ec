#!/usr/bin/env bash
# Where the instructions go on the bare-metal targets: builds the cortex-m4f, cortex-m7, cortex-m55
# and aarch64-virt presets (or those named) and runs target.profile, which traces one generated
# Multiclass-SGCN forward (n = 16) and one UniEdge predict (n = 2) under QEMU and prints each op's
# and function's exact instruction count, checked against the board's counter
# (scripts/target_profile.py, bench/target/profile_main.cpp).
# Usage: scripts/target-profile.sh [cortex-m4f] [cortex-m7] [cortex-m55] [aarch64-virt]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/board-test.sh
run_board_test trajmicro_target_profile '^target\.profile$' "$@"

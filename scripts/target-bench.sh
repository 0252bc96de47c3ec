#!/usr/bin/env bash
# Instruction counts per call on the bare-metal targets: builds the cortex-m4f, cortex-m7,
# cortex-m55 and aarch64-virt presets (or those named) and runs bench/target's image on its QEMU board with
# -icount shift=0, which makes the counts exact and repeatable (bench/target/instruction_counter.hpp).
# Usage: scripts/target-bench.sh [cortex-m4f] [cortex-m7] [cortex-m55] [aarch64-virt]
set -euo pipefail
cd "$(dirname "$0")/.."
presets=("$@")
[ "${#presets[@]}" -gt 0 ] || presets=(cortex-m4f cortex-m7 cortex-m55 aarch64-virt)
scripts/install-cross-deps.sh >/dev/null
for preset in "${presets[@]}"; do
  cmake --preset "${preset}" >/dev/null
  cmake --build --preset "${preset}" --target trajmicro_target_bench >/dev/null
  compiler=$(sed -n 's/^set(CMAKE_CXX_COMPILER "\(.*\)")$/\1/p' build/"${preset}"/CMakeFiles/*/CMakeCXXCompiler.cmake)
  echo "=== ${preset} ($(basename "${compiler}") $("${compiler}" -dumpfullversion), -O3) ==="
  # ctest runs it on the preset's board; -V shows the output, each line behind "<test number>: ".
  ctest --preset "${preset}" -R '^target\.instruction_counter$' -V |
    sed -nE 's/^[0-9]+: (Test command: )?//p' | grep -vE '^(Working Directory|Test timeout)'
done

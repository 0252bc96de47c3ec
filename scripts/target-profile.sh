#!/usr/bin/env bash
# Where the instructions go on the bare-metal targets: builds the cortex-m4f, cortex-m7, cortex-m55
# and aarch64-virt presets (or those named) and runs target.profile, which traces one generated
# Multiclass-SGCN forward (n = 16) and one UniEdge predict (n = 2) under QEMU and prints each op's
# and function's exact instruction count, checked against the board's counter
# (scripts/target_profile.py, bench/target/profile_main.cpp).
# Usage: scripts/target-profile.sh [cortex-m4f] [cortex-m7] [cortex-m55] [aarch64-virt]
set -euo pipefail
cd "$(dirname "$0")/.."
presets=("$@")
[ "${#presets[@]}" -gt 0 ] || presets=(cortex-m4f cortex-m7 cortex-m55 aarch64-virt)
scripts/install-cross-deps.sh >/dev/null
for preset in "${presets[@]}"; do
  cmake --preset "${preset}" >/dev/null
  cmake --build --preset "${preset}" --target trajmicro_target_profile >/dev/null
  compiler=$(sed -n 's/^set(CMAKE_CXX_COMPILER "\(.*\)")$/\1/p' build/"${preset}"/CMakeFiles/*/CMakeCXXCompiler.cmake)
  echo "=== ${preset} ($(basename "${compiler}") $("${compiler}" -dumpfullversion), -O3) ==="
  ctest --preset "${preset}" -R '^target\.profile$' -V |
    sed -nE 's/^[0-9]+: (Test command: )?//p' | grep -vE '^(Working Directory|Test timeout)'
done

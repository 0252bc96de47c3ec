#!/usr/bin/env bash
# Instruction counts per call on the bare-metal targets: builds the cortex-m4f and cortex-m7
# presets (or those named) and runs bench/target's image on its QEMU board with -icount shift=0,
# which makes the counts exact and repeatable (bench/target/instruction_counter.hpp).
# Usage: scripts/target-bench.sh [cortex-m4f] [cortex-m7]
set -euo pipefail
cd "$(dirname "$0")/.."
presets=("$@")
[ "${#presets[@]}" -gt 0 ] || presets=(cortex-m4f cortex-m7)
scripts/install-cross-deps.sh >/dev/null
for preset in "${presets[@]}"; do
  case "${preset}" in
    cortex-m4f) board=mps2-an386 ;;
    cortex-m7) board=mps2-an500 ;;
    *) echo "unknown bare-metal preset ${preset}" >&2; exit 2 ;;
  esac
  cmake --preset "${preset}" >/dev/null
  cmake --build --preset "${preset}" --target trajmicro_target_bench >/dev/null
  echo "=== ${preset} ($(arm-none-eabi-g++ -dumpversion), -O3, QEMU ${board}, -icount shift=0) ==="
  qemu-system-arm -M "${board}" -icount shift=0 -nographic -semihosting \
      -kernel "build/${preset}/bench/target/trajmicro_target_bench.elf"
done

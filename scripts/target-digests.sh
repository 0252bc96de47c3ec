#!/usr/bin/env bash
# Prints the target-check digests of every preset that has been built (scripts/run-tests.sh builds
# them all), one line per preset and check, via ctest so each runs on its own target or emulator.
# Usage: scripts/target-digests.sh [preset ...]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/presets.sh
presets=("$@")
[ "${#presets[@]}" -gt 0 ] || presets=("${all_presets[@]}")
printf '%-14s %-20s %-10s %-10s %s\n' preset check digest committed verdict
for preset in "${presets[@]}"; do
  if [ ! -d "build/${preset}" ]; then
    printf '%-14s (not built)\n' "${preset}"
    continue
  fi
  # ctest -V prefixes the test's output lines with "<test number>: ".
  # A failing check must print its FAIL line, not end the script (pipefail).
  { ctest --preset "${preset}" -R '^target\.checks$' -V 2>/dev/null || true; } |
    sed -nE 's/^[0-9]+: (ok  |FAIL) ([a-z_]+) +(0x[0-9a-f]+) \(expected (0x[0-9a-f]+)\)$/\1 \2 \3 \4/p' |
    while read -r verdict check digest expected; do
      printf '%-14s %-20s %-10s %s %s\n' "${preset}" "${check}" "${digest}" "${expected}" "${verdict}"
    done
done

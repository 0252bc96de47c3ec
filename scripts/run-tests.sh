#!/usr/bin/env bash
# Installs the dependencies, then builds and runs every test in each build flavour:
#   release (g++ -O3), debug (g++ -O0), asan (ASan + UBSan), clang-release (clang++ -O3).
# The bit-exactness regression tests run in all four, so the same bits are proved across
# optimisation levels and compilers. Then the Python reference tests (training/, pytest), which
# cross-check against the release build's CLI. Usage: scripts/run-tests.sh [preset ...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
presets=("$@")
[ "${#presets[@]}" -gt 0 ] || presets=(release debug asan clang-release)
for preset in "${presets[@]}"; do
  echo "=== ${preset} ==="
  cmake --preset "${preset}" >/dev/null
  cmake --build --preset "${preset}"
  ctest --preset "${preset}"
done
echo "=== training (pytest) ==="
scripts/install-training-deps.sh
(cd training && /usr/bin/python3 -m pytest -q -p no:cacheprovider tests)

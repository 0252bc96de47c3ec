#!/usr/bin/env bash
# Installs the dependencies, checks the C/C++ formatting (scripts/check-format.sh), then builds and
# runs every test in each build flavour:
#   release (g++ -O3), asan (ASan + UBSan), clang-release (clang++ -O3),
#   release-v3 (g++ -O3 -march=x86-64-v3, the 8-lane AVX2 kernels; skipped on a CPU without AVX2),
#   release-v4 (g++ -O3 -march=x86-64-v4, the 16-lane AVX-512 kernels; skipped on a CPU without
#   AVX-512), the full GoogleTest suite each;
#   lanes16 (the 16-lane kernel code compiled for AVX2: the target checks, so the digests prove
#   the AVX-512 build's code paths on a machine without AVX-512);
#   gcc-O0, clang-O0, gcc-O2, clang-O2: the target checks only (core, kernels and the
#   bit-exactness digests; the debug preset, the whole suite at -O0, is for debugging, not here);
#   aarch64, riscv64 (Linux cross g++ -O3, the suite under qemu-user), cortex-m4f, cortex-m7
#   (bare metal, the target checks on QEMU's mps2 boards), aarch64-virt (bare metal on QEMU's virt
#   board) - see toolchains/README.md.
# Every flavour runs the target checks, so the committed digests prove the same bits across
# optimisation levels, compilers and targets. Then the Python reference tests (training/,
# pytest), which cross-check against the release build's CLI.
# The presets that cannot build the code generator in-tree (cross, bare metal, the target-check
# builds) use the one this run's release build made (TRAJMICRO_CODEGEN, cmake/HostCodegen.cmake)
# instead of each building its own; without a release build in the same run they build their own.
# Usage: scripts/run-tests.sh [preset ...]   (a preset list skips pytest unless it names release)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/check-format.sh
source scripts/lib/presets.sh
presets=("$@")
[ "${#presets[@]}" -gt 0 ] || presets=("${all_presets[@]}")
codegen=""
for preset in "${presets[@]}"; do
  [[ "${cross_presets}" != *" ${preset} "* ]] || scripts/install-cross-deps.sh
  if [[ "${avx2_presets}" == *" ${preset} "* ]] && ! grep -qw avx2 /proc/cpuinfo; then
    echo "=== ${preset}: skipped, this CPU has no AVX2 ==="
    continue
  fi
  if [[ "${avx512_presets}" == *" ${preset} "* ]] && ! has_x86_64_v4; then
    echo "=== ${preset}: skipped, this CPU has no AVX-512 (its 16-lane code: the lanes16 preset) ==="
    continue
  fi
  echo "=== ${preset} ==="
  began=${SECONDS}
  cmake --preset "${preset}" -DTRAJMICRO_CODEGEN="${codegen}" >/dev/null
  cmake --build --preset "${preset}"
  built=${SECONDS}
  ctest --preset "${preset}"
  echo "=== ${preset}: build $((built - began)) s, tests $((SECONDS - built)) s ==="
  if [ "${preset}" = release ]; then codegen="${PWD}/build/release/codegen/trajmicro-codegen"; fi
done
if [[ " ${presets[*]} " == *" release "* ]]; then
  echo "=== training (pytest) ==="
  scripts/install-training-deps.sh
  (cd training && /usr/bin/python3 -m pytest -q -p no:cacheprovider tests)
fi

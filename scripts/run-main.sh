#!/usr/bin/env bash
# Installs the dependencies, builds the release tool and runs the main job: for now the
# constant-velocity baselines (deterministic and Gaussian) on the benchmark test splits - all five
# ETH/UCY splits and SDD - when the benchmark data is present (TRAJMICRO_DATA_DIR, default
# ../shared/data), else on the small synthetic scene set the project ships.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target trajmicro
tool=build/release/tools/trajmicro/trajmicro
data="${TRAJMICRO_DATA_DIR:-../shared/data}"
if [ -d "${data}/eth-ucy" ] && [ -d "${data}/sdd" ]; then
  for model in cv cv-gauss; do
    "${tool}" eval --model "${model}" --data "${data}/eth-ucy"
    "${tool}" eval --model "${model}" --data "${data}/sdd"
  done
else
  echo "benchmark data not found at ${data}: evaluating on tests/data/synthetic"
  for model in cv cv-gauss; do
    "${tool}" eval --model "${model}" --data tests/data/synthetic
  done
fi

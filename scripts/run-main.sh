#!/usr/bin/env bash
# The main job: installs the dependencies, builds the release tool and the code generator, then
#  1. evaluates every shipped generated model on its benchmark test split, one table with the
#     papers' numbers beside (trajmicro models --data), on the benchmark data when it is present
#     (TRAJMICRO_DATA_DIR, default ../shared/data: eth-ucy/ and sdd/), else on the synthetic
#     scenes the project ships;
#  2. generates one model for firmware (our SGCN ETH weights, MaxAgents 16) and prints its
#     footprint summary;
#  3. draws one scene with a model's prediction (build/main/scene.png).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
echo "== building the release tool and the generator (a few minutes on a fresh clone) =="
cmake --preset release >/dev/null
cmake --build --preset release --target trajmicro trajmicro-codegen
tool=build/release/tools/trajmicro/trajmicro
out=build/main
mkdir -p "${out}"
data="${TRAJMICRO_DATA_DIR:-../shared/data}"

echo "== 1. the shipped models on their benchmark test splits =="
if [ -d "${data}/eth-ucy" ] || [ -d "${data}/sdd" ]; then
  "${tool}" models --data "${data}"
else
  echo "benchmark data not found at ${data}: the models on tests/data/synthetic instead"
  "${tool}" models --data tests/data/synthetic
fi

echo "== 2. one model generated for firmware =="
build/release/codegen/trajmicro-codegen --spec weights/sgcn_eth.json --max-agents 16 --name sgcn_eth_16 \
    --out-dir "${out}/firmware" --report
echo "(C++17, no heap: ${out}/firmware/sgcn_eth_16.{hpp,cpp} and the C interface sgcn_eth_16_c.h)"

echo "== 3. one scene =="
if [ -d "${data}/sdd/test" ] && "${tool}" models | grep -q '^mcsgcn-sdd-official'; then
  "${tool}" plot --model mcsgcn-sdd-official --data "${data}/sdd" --window 3056 --out "${out}/scene.png"
elif [ -d "${data}/eth-ucy/eth/test" ]; then
  "${tool}" plot --model sgcn --data "${data}/eth-ucy" --split eth --window 20 --out "${out}/scene.png"
else
  "${tool}" plot --model cv-gauss --data tests/data/synthetic --window 3 --out "${out}/scene.png"
fi

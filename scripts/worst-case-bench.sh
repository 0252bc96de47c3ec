#!/usr/bin/env bash
# The spread of one forward's cost over the data (docs/firmware.md, "Worst-case execution"): for
# each bare-metal preset (default: cortex-m4f cortex-m7 cortex-m55 aarch64-virt), the generated
# Multiclass-SGCN at n = MaxAgents on the target bench's cost scenes, built as shipped and with
# TRAJMICRO_DENSE_AGGREGATION=ON (no zero column skipped: constant cost), exact emulator counts.
# Prints each scene's count, then per build the most, the least and their ratio, and the dense
# build's price against the shipped one's most.
# Usage: scripts/worst-case-bench.sh [preset ...]
set -euo pipefail
cd "$(dirname "$0")/.."
presets=("$@")
[ "${#presets[@]}" -gt 0 ] || presets=(cortex-m4f cortex-m7 cortex-m55 aarch64-virt)
scripts/install-cross-deps.sh >/dev/null
scenes() {  # the image's "mcsgcn n=.. scene <kind> <count>" lines as "<kind> <count>"
  ctest --test-dir "$1" -R '^target\.instruction_counter$' -V | sed -nE 's/^[0-9]+: mcsgcn n=[0-9]+ scene +([a-z_]+) +([0-9]+)$/\1 \2/p'
}
for preset in "${presets[@]}"; do
  echo "=== ${preset} ==="
  for mode in shipped dense; do
    dir=build/${preset}; flag=OFF
    if [ "${mode}" = dense ]; then dir=build/${preset}-dense; flag=ON; fi
    cmake --preset "${preset}" -B "${dir}" -DTRAJMICRO_DENSE_AGGREGATION=${flag} >/dev/null
    cmake --build "${dir}" --target trajmicro_target_bench >/dev/null
    scenes "${dir}" | sed "s/^/${mode} /" | tee "/tmp/worst-case-${preset}-${mode}.txt"
  done
  awk '{count[$1] = count[$1] " " $3; if (!($1 in max) || $3 > max[$1]) max[$1] = $3;
        if (!($1 in min) || $3 < min[$1]) min[$1] = $3}
       END {for (m in max) printf "%s: most %d, least %d, ratio %.5f\n", m, max[m], min[m], max[m] / min[m];
            printf "dense most / shipped most: %.5f\n", max["dense"] / max["shipped"]}' \
      "/tmp/worst-case-${preset}-shipped.txt" "/tmp/worst-case-${preset}-dense.txt"
done

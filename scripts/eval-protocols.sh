#!/usr/bin/env bash
# A goal-conditioned model's accuracy under both protocols through the generated code, as one
# Markdown table: published (released and i.i.d. sampler, K = 20) and deployable (both samplers,
# K = 20, 10, 5, 1), on an ETH/UCY split's test windows, seeds 0-4; one `trajmicro eval --json`
# per row (the published rows retrieve over the whole expert set, the slow part).
#   scripts/eval-protocols.sh [model] [split] [build]   (default: uniedge-eth-official eth build/release)
set -euo pipefail
cd "$(dirname "$0")/.."
model=${1:-uniedge-eth-official}
split=${2:-eth}
build=${3:-build/release}
[ -d "$build" ] || cmake --preset "$(basename "$build")" >/dev/null
cmake --build "$build" --target trajmicro >/dev/null
out=$(mktemp -d)
row=0
for protocol in published deployable; do
  for sampler in released iid; do
    for k in 20 10 5 1; do
      [ "$protocol" = deployable ] || [ "$k" = 20 ] || continue
      row=$((row + 1))
      "$build/tools/trajmicro/trajmicro" eval --model "$model" --data ../shared/data/eth-ucy --split "$split" \
          --protocol "$protocol" --sampler "$sampler" --goals "$k" --seeds 5 --json --no-progress \
          > "$out/$(printf "%02d" "$row")_${protocol}_${sampler}.json"
    done
  done
done
/usr/bin/python3 scripts/lib/protocol_table.py "$split" "$out"/*.json
rm -rf "$out"

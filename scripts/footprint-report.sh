#!/usr/bin/env bash
# Prints the footprint of every generated model at MaxAgents 8/16/32/64 from the linked images of a
# Cortex-M preset (tests/target; default cortex-m7), as a Markdown table and as JSON for
# tests/target/footprint_<core>.json (footprint_cortex_m7.json, footprint_cortex_m55.json; the
# preset builds footprint images only where that file exists, a copy of another core's to start one). Builds the
# preset first.
# Usage: scripts/footprint-report.sh [cortex-m7 | cortex-m55]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-cortex-m7}
cmake --preset "${preset}" >/dev/null
cmake --build --preset "${preset}" >/dev/null
ctest --preset "${preset}" -R '^footprint\.[a-z_]+_[0-9]+$' -V 2>/dev/null | sed -nE 's/^[0-9]+: footprint ([a-z_0-9]+) (\{.*\})$/\1 \2/p' |
  python3 -c '
import json, sys
rows = {}
for line in sys.stdin:
    key, data = line.split(" ", 1)
    rows[key] = json.loads(data)
keys = sorted(rows, key=lambda k: (k.rsplit("_", 1)[0], int(k.rsplit("_", 1)[1])))
print("| model | MaxAgents | flash | weights | goal database | trajmicro code | other flash | arena | other static RAM | stack measured | stack .su chain |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for k in keys:
    r = rows[k]
    model, m = k.rsplit("_", 1)
    print(f"| {model} | {m} | " + " | ".join(f"{r[f]:,}" for f in ("flash_bytes", "weights_bytes", "goal_database_bytes", "trajmicro_code_bytes",
          "other_flash_bytes", "arena_bytes", "other_static_ram_bytes", "stack_measured_bytes", "stack_su_chain_bytes")) + " |")
print()
print(json.dumps({k: rows[k] for k in keys}, indent=2))
'

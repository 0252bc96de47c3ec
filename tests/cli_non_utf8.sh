#!/usr/bin/env bash
# A track file and a split folder whose names are not UTF-8 (Latin-1 e-acute): `windows --json`
# and `eval --json` must print JSON (the bytes replaced), not abort.
#   cli_non_utf8.sh <trajmicro> <synthetic data folder> <scratch folder>
set -euo pipefail
tool=$1 synthetic=$2 work=$3
rm -rf "${work}"
split="${work}/split_$(printf '\351')"
mkdir -p "${split}/test"
cp "${synthetic}/test/crossing.txt" "${split}/test/caf$(printf '\351').txt"
"${tool}" windows --data "${split}" --json | grep -q '"files"'
"${tool}" eval --model cv --data "${split}" --json | grep -q '"best_of_k.ade"'
echo "non-UTF-8 names: ok"

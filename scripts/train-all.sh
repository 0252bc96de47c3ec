#!/usr/bin/env bash
# Trains (or resumes) every shipped model, two runs at a time (one per core), then exports each
# finished run to weights/. Runs resume from training/checkpoints/<run>/last.pt, so the script can
# be stopped and started again across sessions; commit training/checkpoints (git add -f) to carry
# an unfinished run to the next session.
#   SGCN on the five ETH/UCY splits: the released recipe with lr 1e-3 instead of 1e-4, 150 epochs.
#   With 256 windows per step an ETH/UCY training split gives only ~10 optimizer steps per epoch;
#   the released lr stopped still improving after 150 epochs (best val at the last epoch), while
#   lr 1e-3 beat its final val loss and test ADE/FDE within 30 epochs (docs/results.md).
#   Multiclass-SGCN on SDD: the released recipe cut to 60 epochs (about 4.5 h on one core): the
#   released SDD run reached its best validation loss at epoch 33 (args.json), before the first
#   learning-rate drop at 50, so epochs past 60 are not expected to improve the kept checkpoint.
set -euo pipefail
cd "$(dirname "$0")/../training"
py=/usr/bin/python3
data=../../shared/data
# model split epochs lr name; the longest run first, so the other slot works through the rest.
runs=("mcsgcn sdd 60 1e-4 mcsgcn_sdd" "sgcn eth-ucy/eth 150 1e-3 sgcn_eth" "sgcn eth-ucy/hotel 150 1e-3 sgcn_hotel"
      "sgcn eth-ucy/univ 150 1e-3 sgcn_univ" "sgcn eth-ucy/zara1 150 1e-3 sgcn_zara1"
      "sgcn eth-ucy/zara2 150 1e-3 sgcn_zara2")
mkdir -p checkpoints
run_one() {
  local model=$1 split=$2 epochs=$3 lr=$4 name=$5
  "$py" -m trajmicro_train.train --model "$model" --data "$data/$split" --out "checkpoints/$name" \
      --epochs "$epochs" --lr "$lr" >> "checkpoints/$name.log" 2>&1
  "$py" -m trajmicro_train.export --run "checkpoints/$name" --data "$data/$split" --name "$name" \
      >> "checkpoints/$name.log" 2>&1
}
for spec in "${runs[@]}"; do
  # Two at a time: wait for a free slot.
  while [ "$(jobs -rp | wc -l)" -ge 2 ]; do sleep 10; done
  # shellcheck disable=SC2086
  run_one $spec &
done
wait
"$py" -m trajmicro_train.goldens

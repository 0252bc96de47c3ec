#!/usr/bin/env bash
# Trains (or resumes) UniEdge on the five ETH/UCY splits, one run at a time on one core (the other
# core stays free for building and testing). Runs resume from training/checkpoints/<run>/last.pt;
# commit training/checkpoints (git add -f) to carry an unfinished run to the next session.
# Recipe and what it changes from the released one: trajmicro_train/train_uniedge.py.
#   400 epochs of ours (every window once per epoch, in one of the 24 rotations: 1/6 of the released
#   100 epochs x 24 rotations), lr halved at 200; about 45 s an epoch (5 h) on one core here.
#   The matrix products run on OpenBLAS where libopenblas0-serial is installed (Debian's reference
#   BLAS is about 4x slower here); the system BLAS that the goldens are made with is left as it is.
# UNIEDGE_LR=0.005 scripts/train-uniedge.sh zara1 trains at another starting learning rate, into
# checkpoints/uniedge_<split>_lr<rate> (ZARA1's run at 0.01 was unstable: docs/results.md).
set -euo pipefail
cd "$(dirname "$0")/../training"
py=/usr/bin/python3
data=../../shared/data/eth-ucy
openblas=/usr/lib/x86_64-linux-gnu/openblas-serial
if [ -f "$openblas/libblas.so.3" ]; then export LD_LIBRARY_PATH="$openblas${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"; fi
mkdir -p checkpoints
for split in "${@:-hotel univ zara1 zara2 eth}"; do
  for s in $split; do
    run="uniedge_$s${UNIEDGE_LR:+_lr$UNIEDGE_LR}"
    echo "LD_LIBRARY_PATH=${LD_LIBRARY_PATH:-}" >> "checkpoints/$run.log"
    "$py" -m trajmicro_train.train_uniedge --data "$data/$s" --out "checkpoints/$run" \
        --epochs 400 --milestones 200 400 --lr "${UNIEDGE_LR:-0.01}" >> "checkpoints/$run.log" 2>&1
  done
done

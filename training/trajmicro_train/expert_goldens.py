"""Writes (or checks) the expert-set goldens of the C++ reader (codegen/models/uniedge/src/experts.cpp):
for each split, the size of its expert set (uniedge_goals.expert_set) and 17 of its experts, evenly
spaced, as exact float32 values. tests/golden/uniedge-experts/<split>.json; the C++ test reads the
same training files and must give the same count and the same bits.

    python3 -m trajmicro_train.expert_goldens [--check]
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from .golden_files import write_or_check
from .uniedge_goals import expert_set

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SHARED = os.path.normpath(os.path.join(ROOT, "..", "shared"))
OUT = os.path.join(ROOT, "tests", "golden", "uniedge-experts")
SPLITS = ("eth",)
PICKS = 17


def golden(split: str) -> dict:
    experts = expert_set(os.path.join(SHARED, "data", "eth-ucy", split, "train"))
    count = len(experts)
    picks = sorted({i * (count - 1) // (PICKS - 1) for i in range(PICKS)})
    return {"generator": "training/trajmicro_train/expert_goldens.py", "split": split,
            "train": f"data/eth-ucy/{split}/train", "count": count,
            "experts": [{"index": int(i), "displacements": [float(np.float32(v)).hex() for v in experts[i].reshape(-1)]}
                        for i in picks]}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args(argv)
    os.makedirs(OUT, exist_ok=True)
    different = 0
    for split in SPLITS:
        text = json.dumps(golden(split), indent=1) + "\n"
        different += write_or_check(os.path.join(OUT, f"{split}.json"), text, args.check)
    return 1 if different else 0


if __name__ == "__main__":
    sys.exit(main())

"""The input range a model accepts, from the data it was trained on: a spec's "input_range".

    cd training && /usr/bin/python3 -m trajmicro_train.input_range ../weights/sgcn_eth.json          # prints
    cd training && /usr/bin/python3 -m trajmicro_train.input_range --write ../weights/*.json \
        ../codegen/specs/*.json                                                                       # sets it

The SGCN family reads only the observed displacements. `trained_max_step` is the largest |dx| or
|dy| of any observed step of any window of the spec's training split (<dataset>/train, model units,
in float32 as the forward computes it: float(p_t) - float(p_{t-1})); the forward accepts steps up to
`max_step` = 2 x that and refuses longer ones with kOutsideModelRange. The factor 2 is our
choice: room for faster motion than the training set holds, while refusing scenes (e.g. a tracker's
id switch across the scene, or pixels given where metres are expected) whose steps the model has
never seen and turns into meaningless spreads. tests/host/benchmark_data_test.cpp recomputes
trained_max_step from the C++ windows and checks every registered spec against it.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from . import data as tdata

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.path.join(os.path.dirname(os.path.dirname(HERE)), "..", "shared")
MARGIN = 2.0
OBS_LEN = 8


def trained_max_step(train_dir: str, divisor: float) -> float:
    """Largest |component| of an observed step over the windows of train_dir, float32 arithmetic."""
    largest = np.float32(0.0)
    for w in tdata.load_split(train_dir, divisor=divisor):
        obs = w.positions[:, :OBS_LEN].astype(np.float32)
        steps = obs[:, 1:] - obs[:, :-1]
        largest = max(largest, np.float32(np.abs(steps).max()))
    return float(largest)


def input_range(spec: dict, train_dir: str = "") -> dict:
    """The spec's input_range, from train_dir (default: <shared>/<spec's dataset>/train)."""
    train = train_dir or os.path.join(SHARED, spec["dataset"], "train")
    m = trained_max_step(train, float(spec["coordinate_divisor"]))
    return {"max_step": float(np.float32(MARGIN * m)), "trained_max_step": m,
            "source": f"largest observed |dx|, |dy| of {spec['dataset']}/train, times {MARGIN:g} "
                      "(training/trajmicro_train/input_range.py)"}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("specs", nargs="+")
    parser.add_argument("--write", action="store_true", help="set input_range in each spec file")
    args = parser.parse_args(argv)
    for path in args.specs:
        with open(path) as f:
            spec = json.load(f)
        spec["input_range"] = input_range(spec)
        r = spec["input_range"]
        print(f"{path}: trained_max_step {r['trained_max_step']!r}  max_step {r['max_step']!r}")
        if args.write:
            with open(path, "w") as f:
                f.write(json.dumps(spec, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Specs for the authors' released checkpoints: codegen/specs/sgcn_<split>_official.json (SGCN) and
codegen/specs/uniedge_eth_official.json (UniEdge).

    cd training && /usr/bin/python3 -m trajmicro_train.official_specs           # writes the five specs
    cd training && /usr/bin/python3 -m trajmicro_train.official_specs --check   # compares with the files

Each spec holds only names, shapes and the sha256 of ../shared/checkpoints/sgcn-<split>/val_best.safetensors
(the same tensors as val_best.pth under the authors' names); the weights are read from there at
build time and never copied. The name map is model.official_name's, the one the PyTorch side loads
the .pth files with, so both sides read the same tensors.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys

from . import safetensors_io
from .input_range import input_range
from .model import GCN_WIDTH, HEADS, MODEL_WIDTH, NUM_MASK_LAYERS, SGCN, official_name
from . import export_uniedge, uniedge

HERE = os.path.dirname(os.path.abspath(__file__))
PROJECT = os.path.dirname(os.path.dirname(HERE))
CHECKPOINTS = os.path.join(PROJECT, "..", "shared", "checkpoints")
SPLITS = ("eth", "hotel", "univ", "zara1", "zara2")


def spec_text(split: str) -> str:
    path = os.path.join(CHECKPOINTS, f"sgcn-{split}", "val_best.safetensors")
    with open(path, "rb") as f:
        blob = f.read()
    tensors, _ = safetensors_io.loads(blob)
    model = SGCN(class_features=False, mask="fixed")
    shapes = {name: list(p.shape) for name, p in model.state_dict().items()}
    stored = {}
    for key, value in tensors.items():
        name = official_name(key, class_features=False)
        if name is None or name not in shapes or list(value.shape) != shapes[name]:
            raise KeyError(f"{path}: stored tensor {key} does not fit the SGCN module")
        stored[name] = key
    if set(stored) != set(shapes):
        raise KeyError(f"{path}: lacks {sorted(set(shapes) - set(stored))}")
    spec = {
        "format": "trajmicro-model-spec",
        "version": 1,
        "model": "sgcn",
        "config": {"class_features": False, "mask": "fixed", "obs_len": model.obs_len, "pred_len": model.pred_len,
                   "heads": HEADS, "width": MODEL_WIDTH, "gcn_width": GCN_WIDTH, "mask_layers": NUM_MASK_LAYERS,
                   "tcn_layers": len(model.tcn)},
        "coordinate_divisor": 1.0,
        "dataset": f"data/eth-ucy/{split}",
        "weights": f"../../../shared/checkpoints/sgcn-{split}/val_best.safetensors",
        "sha256": hashlib.sha256(blob).hexdigest(),
        "tensors": shapes,
        "stored_names": stored,
        "unused_tensors": [],
        "source": f"the SGCN authors' released {split} checkpoint (shuaishiliu/SGCN val_best.pth, as safetensors); "
                  "read from ../shared/checkpoints at build time, never copied; written by "
                  "training/trajmicro_train/official_specs.py",
    }
    spec["input_range"] = input_range(spec)
    return json.dumps(spec, indent=2) + "\n"


def uniedge_spec_text() -> str:
    """The UniEdge ETH checkpoint: its stored names are the module's own; 34 tensors unused."""
    path = os.path.join(CHECKPOINTS, "uniedge-eth", "val_best.safetensors")
    with open(path, "rb") as f:
        blob = f.read()
    tensors, _ = safetensors_io.loads(blob)
    model = uniedge.UniEdge()
    shapes = {name: list(p.shape) for name, p in model.state_dict().items()}
    unused = sorted(k for k in tensors if k.startswith(uniedge.UNUSED_PREFIXES))
    for name, shape in shapes.items():
        if name not in tensors or list(tensors[name].shape) != shape:
            raise KeyError(f"{path}: {name} {shape} missing or of another shape")
    if set(tensors) - set(shapes) - set(unused):
        raise KeyError(f"{path}: unexpected tensors {sorted(set(tensors) - set(shapes) - set(unused))}")
    spec = export_uniedge.uniedge_spec(
        shapes, "data/eth-ucy/eth", "../../../shared/checkpoints/uniedge-eth/val_best.safetensors",
        hashlib.sha256(blob).hexdigest(), "../../../shared/data/eth-ucy/eth/train", unused,
        "the UniEdge authors' released ETH checkpoint (Carrotsniper/UniEdge val_best.pth, as "
        "safetensors); read from ../shared/checkpoints at build time, never copied; written by "
        "training/trajmicro_train/official_specs.py")
    return json.dumps(spec, indent=2) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="compare with the committed specs")
    args = parser.parse_args(argv)
    different = 0
    specs = [(f"sgcn_{split}_official.json", lambda split=split: spec_text(split)) for split in SPLITS]
    specs.append(("uniedge_eth_official.json", uniedge_spec_text))
    for name, make in specs:
        out = os.path.join(PROJECT, "codegen", "specs", name)
        text = make()
        if args.check:
            same = os.path.exists(out) and open(out).read() == text
            print(f"{'same' if same else 'DIFFERENT'}  {os.path.relpath(out, PROJECT)}")
            different += 0 if same else 1
        else:
            with open(out, "w") as f:
                f.write(text)
            print(f"wrote {os.path.relpath(out, PROJECT)}")
    return 1 if different else 0


if __name__ == "__main__":
    sys.exit(main())

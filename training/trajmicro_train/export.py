"""Exports a training run's best-validation weights to weights/ with a spec and a manifest line.

    cd training && /usr/bin/python3 -m trajmicro_train.export --run checkpoints/sgcn_eth \
        --data ../../shared/data/eth-ucy/eth --name sgcn_eth

A UniEdge run (config.json's model "uniedge") is exported by export_uniedge.py, which measures
through the generated code of --build; what follows is the SGCN family's export.

Writes weights/<name>.safetensors (this module's parameter names), weights/<name>.json (the spec
the code generator reads) and replaces or appends the line for <name> in weights/MANIFEST.md with
the recipe, the split, the sha256 and the test and validation ADE/FDE (published protocol: best-of-20 and
mean-of-20 with i.i.d. per-step sampling, mean ± std over 5 seeds; no future used, so deployable too).
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys

import numpy as np
import torch

from . import data as tdata
from . import safetensors_io
from .input_range import input_range
from .evaluate import evaluate, load_run, summarize
from .model import GCN_WIDTH, HEADS, MODEL_WIDTH, NUM_MASK_LAYERS, SGCN
from .train import OLD_NLL_FORM

HERE = os.path.dirname(os.path.abspath(__file__))
PROJECT = os.path.dirname(os.path.dirname(HERE))
WEIGHTS = os.path.join(PROJECT, "weights")
MODEL_NAMES = {"sgcn": "sgcn", "mcsgcn": "multiclass-sgcn"}


def spec_for(model_key: str, model: SGCN, divisor: float, weights_file: str, sha: str, dataset: str,
             train_dir: str) -> dict:
    spec = {
        "format": "trajmicro-model-spec",
        "version": 1,
        "model": MODEL_NAMES[model_key],
        "config": {"class_features": model.class_features, "mask": model.mask, "obs_len": model.obs_len,
                   "pred_len": model.pred_len, "heads": HEADS, "width": MODEL_WIDTH, "gcn_width": GCN_WIDTH,
                   "mask_layers": NUM_MASK_LAYERS, "tcn_layers": len(model.tcn)},
        "coordinate_divisor": divisor,
        "dataset": dataset,
        "weights": weights_file,
        "sha256": sha,
        "tensors": {name: list(p.shape) for name, p in model.state_dict().items()},
    }
    spec["input_range"] = input_range(spec, train_dir)  # the data the run was trained on
    return spec


def update_manifest(weights_dir: str, name: str, line: str) -> None:
    path = os.path.join(weights_dir, "MANIFEST.md")
    with open(path) as f:
        lines = f.read().splitlines()
    lines = [l for l in lines if l.strip() != "(none yet)" and not l.startswith(f"| {name}.safetensors |")]
    lines.append(line)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="export a run's best weights to weights/")
    parser.add_argument("--run", required=True, help="training run folder (best.pt, config.json, history.json)")
    parser.add_argument("--data", required=True, help="split folder with test/")
    parser.add_argument("--name", required=True, help="weights/<name>.*")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--weights-dir", default=WEIGHTS)
    parser.add_argument("--build", default=os.path.join(PROJECT, "build", "release"),
                        help="UniEdge: the configured native build whose trajmicro tool measures the export")
    args = parser.parse_args(argv)

    with open(os.path.join(args.run, "config.json")) as f:
        config = json.load(f)
    with open(os.path.join(args.run, "history.json")) as f:
        history = json.load(f)
    model_key = config["model"]
    if model_key == "uniedge":
        from . import export_uniedge
        print(export_uniedge.export(args, config, history, args.weights_dir, update_manifest))
        return 0
    model = load_run(args.run).eval()

    test = tdata.load_split(os.path.join(args.data, "test"))
    val = tdata.load_split(os.path.join(args.data, "val"))
    sdd = test[0].class_ids[0] != tdata.NO_CLASS
    divisor = 10.0 if sdd else 1.0
    torch.set_num_threads(1)
    result = summarize([evaluate(model, test, seed=s, scale=divisor) for s in range(args.seeds)])
    val_result = summarize([evaluate(model, val, seed=s, scale=divisor) for s in range(args.seeds)])

    os.makedirs(args.weights_dir, exist_ok=True)
    weights_file = f"{args.name}.safetensors"
    tensors = {k: v.numpy() for k, v in model.state_dict().items()}
    blob = safetensors_io.save(os.path.join(args.weights_dir, weights_file), tensors,
                               {"model": MODEL_NAMES[model_key], "source": "trajmicro training run"})
    sha = hashlib.sha256(blob).hexdigest()
    split = os.path.relpath(os.path.abspath(args.data), os.path.join(PROJECT, "..", "shared"))
    spec = spec_for(model_key, model, divisor, weights_file, sha, split, os.path.join(config["data"], "train"))
    with open(os.path.join(args.weights_dir, f"{args.name}.json"), "w") as f:
        json.dump(spec, f, indent=2)
        f.write("\n")

    epochs_run = len(history["history"])
    wall_min = sum(h["seconds"] for h in history["history"]) / 60
    best = history["best"]
    recipe = (f"trajmicro_train.train: Adam lr {config['lr']:g}, {config['batch_windows']} windows/step, clip "
              f"{config['clip_grad']:g}, MultiStepLR {config['milestones']} x0.5, {epochs_run}/{config['epochs']} "
              f"epochs run, best val epoch {best['epoch']} (val NLL {best['val_loss']:.4f}), NLL "
              f"{config.get('nll', OLD_NLL_FORM)}, seed {config['seed']}, "
              f"{wall_min:.0f} min on 1 CPU thread")
    unit = "px" if sdd else "m"

    def metrics(part: str, r: dict) -> str:
        return (f"{part} minADE/minFDE {r['best_of_k.ade']:.3f}±{r['best_of_k.ade_std']:.3f}/"
                f"{r['best_of_k.fde']:.3f}±{r['best_of_k.fde_std']:.3f} {unit}, avgADE/avgFDE "
                f"{r['mean_of_k.ade']:.3f}/{r['mean_of_k.fde']:.3f} ({r['windows']} windows, {r['agents']} agents)")

    measured = (f"{metrics('test', result)}; {metrics('val', val_result)}; K=20, {args.seeds} seeds "
                f"(published protocol = deployable)")
    line = f"| {weights_file} | {MODEL_NAMES[model_key]} | {recipe} | {split} (train/val/test) | {sha} | {measured} |"
    update_manifest(args.weights_dir, args.name, line)
    print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Exports a UniEdge training run (train_uniedge.py) to weights/ with its spec and manifest line.

    cd training && /usr/bin/python3 -m trajmicro_train.export --run checkpoints/uniedge_hotel \
        --data ../../shared/data/eth-ucy/hotel --name uniedge_hotel

(export.py hands a UniEdge run to this module.) Writes weights/<name>.safetensors (the module's
parameter names, which are the released checkpoint's), weights/<name>.json (the spec; its device
goal database is drawn from the split's own training experts, as the official model's is) and the
manifest line.

The manifest's numbers are measured through the generated code (`trajmicro eval`), not the PyTorch
reference: the reference's retrieval over a whole expert set takes hours per split on this machine,
and the generated forward is the C++ float reference's bit for bit and the PyTorch reference's within
the golden tolerance (docs/results.md). So the export rebuilds the tool of --build (the new spec
registers itself there), then evaluates the test split with the released sampler, K = 20, over
--seeds seeds, under both protocols:
  deployable  goals from the spec's goal database, 20 hypotheses, one future each, best-of-20;
  published   the whole expert set, each agent's goal from its true future (to compare with the
              paper only).
"""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
from typing import Dict, List

import torch

from . import safetensors_io, uniedge
from .input_range import input_range
from .train import NLL_CAP

HERE = os.path.dirname(os.path.abspath(__file__))
PROJECT = os.path.dirname(os.path.dirname(HERE))
# The device goal database: 862 entries of 76 bytes fit 64 KiB; 100 nearest retrieved, 20 centres.
GOAL_DATABASE = {"entries": 862, "retrieved": 100, "hypotheses": 20}
PROTOCOLS = ("deployable", "published")


def uniedge_spec(shapes: Dict[str, List[int]], dataset: str, weights: str, sha: str, experts: str, unused: List[str],
                 source: str, train_dir: str = "") -> dict:
    """A UniEdge spec (the generator's input). dataset: "data/eth-ucy/<split>"; weights and experts
    relative to the spec's folder; shapes: the module's state_dict shapes (stored under its names)."""
    spec = {
        "format": "trajmicro-model-spec",
        "version": 1,
        "model": "uniedge",
        "config": {"obs_len": uniedge.OBS_LEN, "pred_len": uniedge.PRED_LEN, "patch_len": uniedge.PATCH_LEN,
                   "patch_stride": uniedge.PATCH_STRIDE, "dist_threshold": int(uniedge.DIST_THRESHOLD),
                   "width": uniedge.WIDTH, "heads": uniedge.HEADS, "ffn_width": uniedge.FFN_WIDTH,
                   "layers": uniedge.LAYERS, "hodge_k": 1,
                   # The device's goal database (codegen/models/uniedge: derived from the expert set at
                   # build time).
                   "goal_database": dict(experts=experts, **GOAL_DATABASE)},
        "coordinate_divisor": 1.0,
        "dataset": dataset,
        "weights": weights,
        "sha256": sha,
        "tensors": shapes,
        "stored_names": {name: name for name in shapes},
        "unused_tensors": unused,
        "source": source,
    }
    spec["input_range"] = input_range(spec, train_dir)
    return spec


def cli_metrics(build: str, cli_name: str, data_root: str, split: str, protocol: str, seeds: int) -> dict:
    """`trajmicro eval` of the registered model on <split>/test, released sampler, K = 20."""
    tool = os.path.join(build, "tools", "trajmicro", "trajmicro")
    out = subprocess.run([tool, "eval", "--model", cli_name, "--data", data_root, "--split", split, "--protocol",
                          protocol, "--sampler", "released", "--goals", "20", "--seeds", str(seeds), "--json",
                          "--no-progress"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)["splits"][split]


def export(args, config: dict, history: dict, weights_dir: str, update_manifest) -> str:
    model = uniedge.UniEdge()
    model.load_state_dict(torch.load(os.path.join(args.run, "best.pt"), map_location="cpu"))
    state = model.state_dict()
    os.makedirs(weights_dir, exist_ok=True)
    weights_file = f"{args.name}.safetensors"
    blob = safetensors_io.save(os.path.join(weights_dir, weights_file), {k: v.numpy() for k, v in state.items()},
                               {"model": "uniedge", "source": "trajmicro training run"})
    sha = hashlib.sha256(blob).hexdigest()
    split = os.path.basename(os.path.normpath(args.data))
    dataset = f"data/eth-ucy/{split}"
    experts = os.path.relpath(os.path.join(os.path.abspath(args.data), "train"), os.path.abspath(weights_dir))
    spec = uniedge_spec({k: list(v.shape) for k, v in state.items()}, dataset, weights_file, sha, experts, [],
                        "trajmicro_train.train_uniedge, exported by training/trajmicro_train/export_uniedge.py",
                        os.path.join(config["data"], "train"))
    with open(os.path.join(weights_dir, f"{args.name}.json"), "w") as f:
        json.dump(spec, f, indent=2)
        f.write("\n")

    # The new spec registers itself at configure time (cmake/models.cmake); the tool then holds it.
    subprocess.run(["cmake", "--build", args.build, "--target", "trajmicro"], check=True, capture_output=True)
    cli_name = args.name[:-len(f"_{split}")]
    data_root = os.path.dirname(os.path.abspath(args.data))
    measured = {p: cli_metrics(args.build, cli_name, data_root, split, p, args.seeds) for p in PROTOCOLS}

    epochs_run = len(history["history"])
    hours = sum(h["seconds"] for h in history["history"]) / 3600
    best = history["best"]
    # Epochs at the loss cap (no gradient) and the recoveries from them (train_uniedge.py).
    capped = sum(1 for h in history["history"] if not h["val_loss"] < NLL_CAP - 1e-3)
    recoveries = sum(1 for h in history["history"] if h.get("recovered"))
    diverged = (f", {capped} epochs at the loss cap, {recoveries} recover{'y' if recoveries == 1 else 'ies'} "
                f"(best.pt reloaded, lr halved)") if capped else ""
    recipe = (f"trajmicro_train.train_uniedge: SGD lr {config['lr']:g} momentum {config['momentum']:g} weight decay "
              f"{config['weight_decay']:g}, {config['batch_windows']} windows/step, clip {config['clip_grad']:g}, "
              f"MultiStepLR {config['milestones']} x0.5, {epochs_run}/{config['epochs']} epochs run (one random "
              f"rotation of 24 per window and epoch), goal = true last displacement, best val epoch {best['epoch']} "
              f"(val NLL {best['val_loss']:.4f}){diverged}, seed {config['seed']}, {hours:.1f} h on 1 CPU thread")

    def metrics(protocol: str, r: dict) -> str:
        where = ("goal database of 862 entries, 20 hypotheses" if protocol == "deployable"
                 else "whole expert set, goal from the true future")
        return (f"{protocol} ({where}): minADE/minFDE {r['best_of_k.ade']:.3f}±{r.get('best_of_k.ade_std', 0):.3f}/"
                f"{r['best_of_k.fde']:.3f}±{r.get('best_of_k.fde_std', 0):.3f} m, mean-traj ADE/FDE "
                f"{r['mean_traj.ade']:.3f}/{r['mean_traj.fde']:.3f}")

    first = measured[PROTOCOLS[0]]
    text = "; ".join(metrics(p, measured[p]) for p in PROTOCOLS)
    summary = (f"test {text} ({first['windows']} windows, {first['agents']} agents); K=20, released sampler, "
               f"{args.seeds} seeds, generated C++ (trajmicro eval)")
    line = f"| {weights_file} | uniedge | {recipe} | {dataset} (train/val/test) | {sha} | {summary} |"
    update_manifest(weights_dir, args.name, line)
    return line

"""Evaluation of the PyTorch reference models: sampling and metrics as the released code does them.

Published protocol (Multiclass-SGCN's test_pred.py): per window, K = 20 futures, each future step
drawn i.i.d. from the head's bivariate normal; positions = last observed position + cumulative sum;
the truth is the last observed position + cumulative sum of the true displacements; SDD errors
are multiplied by 10 (pixels). Per agent: ADE_k, FDE_k; best-of-K = min_k ADE_k and min_k FDE_k
taken separately; mean-of-K = averages over k; reported = mean over all agents of all windows.
Nothing here looks at the future before predicting, so this is also the deployable protocol.

    /usr/bin/python3 -m trajmicro_train.evaluate --official ../shared/checkpoints/multiclass-sgcn-sdd/val_best.pth \
        --data ../shared/data/sdd --seeds 5
    /usr/bin/python3 -m trajmicro_train.evaluate --official ../../shared/checkpoints/sgcn-eth/val_best.pth \
        --data ../../shared/data/eth-ucy/eth      # the released SGCN of one ETH/UCY split
    /usr/bin/python3 -m trajmicro_train.evaluate --run checkpoints/sgcn_eth --data ../../shared/data/eth-ucy/eth \
        [--part val]                          # one of our runs (its best.pt), finished or not
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from typing import Dict, List

import numpy as np
import torch

from . import data as tdata
from .model import MODELS, SGCN, features_from_window, official_model


def window_tensors(window: tdata.Window):
    """Observed features input, last observed position and the true future, all float32 as the
    released loader's tensors (displacements computed in float64, then cast)."""
    rel = window.displacements()
    rel_obs = torch.from_numpy(rel[:, :tdata.OBS_LEN]).float()          # (N, 8, 2)
    rel_future = torch.from_numpy(rel[:, tdata.OBS_LEN:]).float()       # (N, 12, 2)
    last_obs = torch.from_numpy(window.positions[:, tdata.OBS_LEN - 1]).float()  # (N, 2)
    classes = torch.from_numpy(window.class_ids.astype(np.int64))
    return rel_obs, rel_future, last_obs, classes


def sample_futures(head: torch.Tensor, last_obs: torch.Tensor, k: int, generator: torch.Generator) -> torch.Tensor:
    """head (12, N, 5) -> (K, 12, N, 2) absolute positions; i.i.d. per step (Cholesky form)."""
    mean = head[..., 0:2]
    sx, sy, rho = torch.exp(head[..., 2]), torch.exp(head[..., 3]), torch.tanh(head[..., 4])
    z = torch.randn((k,) + tuple(mean.shape), generator=generator)
    dx = mean[..., 0] + sx * z[..., 0]
    dy = mean[..., 1] + sy * (rho * z[..., 0] + torch.sqrt(1.0 - rho * rho) * z[..., 1])
    steps = torch.stack([dx, dy], dim=-1)
    return last_obs + torch.cumsum(steps, dim=1)


def agent_errors(pred: np.ndarray, truth: np.ndarray, scale: float):
    """pred (K, 12, N, 2), truth (12, N, 2) -> per agent (best_ade, best_fde, mean_ade, mean_fde)."""
    err = np.sqrt(((pred.astype(np.float64) - truth.astype(np.float64)) ** 2).sum(-1)) * scale  # (K, 12, N)
    ade = err.mean(axis=1)  # (K, N)
    fde = err[:, -1]
    return ade.min(0), fde.min(0), ade.mean(0), fde.mean(0)


@torch.no_grad()
def evaluate(model: SGCN, windows: List[tdata.Window], seed: int, k: int = 20, scale: float = 1.0,
             progress: bool = False) -> Dict[str, float]:
    model.eval()
    generator = torch.Generator().manual_seed(seed)
    sums = np.zeros(6)
    agents = 0
    start = time.time()
    for index, window in enumerate(windows):
        rel_obs, rel_future, last_obs, classes = window_tensors(window)
        v = features_from_window(rel_obs, classes, model.class_features)
        head = model(v)
        pred = sample_futures(head, last_obs, k, generator).numpy()
        truth = (last_obs + torch.cumsum(rel_future.permute(1, 0, 2), dim=0)).numpy()  # (12, N, 2)
        best_ade, best_fde, mean_ade, mean_fde = agent_errors(pred, truth, scale)
        mean_traj = (last_obs + torch.cumsum(head[..., :2], dim=0)).numpy()[None]
        traj_ade, traj_fde, _, _ = agent_errors(mean_traj, truth, scale)
        for i, values in enumerate((best_ade, best_fde, mean_ade, mean_fde, traj_ade, traj_fde)):
            sums[i] += values.sum()
        agents += window.num_agents
        if progress and (index + 1) % 500 == 0:
            print(f"\r  seed {seed}: {index + 1}/{len(windows)} windows", end="", file=sys.stderr, flush=True)
    if progress:
        print("", file=sys.stderr)
    m = sums / max(agents, 1)
    return {"windows": len(windows), "agents": agents, "best_of_k.ade": m[0], "best_of_k.fde": m[1],
            "mean_of_k.ade": m[2], "mean_of_k.fde": m[3], "mean_traj.ade": m[4], "mean_traj.fde": m[5],
            "wall_s": time.time() - start}


def summarize(runs: List[Dict[str, float]]) -> Dict[str, float]:
    out = {"windows": runs[0]["windows"], "agents": runs[0]["agents"], "seeds": len(runs)}
    for key in ("best_of_k.ade", "best_of_k.fde", "mean_of_k.ade", "mean_of_k.fde", "mean_traj.ade", "mean_traj.fde"):
        values = np.array([r[key] for r in runs])
        out[key] = float(values.mean())
        out[key + "_std"] = float(values.std(ddof=1)) if len(values) > 1 else 0.0
    out["wall_s"] = float(sum(r["wall_s"] for r in runs))
    return out


def load_run(run_dir: str) -> SGCN:
    """The best-validation weights of one of our training runs (train.py's config.json + best.pt)."""
    with open(os.path.join(run_dir, "config.json")) as f:
        config = json.load(f)
    class_features, mask = MODELS[config["model"]]
    model = SGCN(class_features, mask)
    model.load_state_dict(torch.load(os.path.join(run_dir, "best.pt"), map_location="cpu"))
    return model


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--official", help="released Multiclass-SGCN or SGCN state dict (.pth)")
    source.add_argument("--run", help="one of our training runs (config.json + best.pt, finished or not)")
    parser.add_argument("--data", required=True, help="dataset folder holding test/ (e.g. ../shared/data/sdd)")
    parser.add_argument("--part", default="test", choices=("test", "val"), help="which part of the split")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0, help="first seed")
    parser.add_argument("--samples", type=int, default=20)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--limit", type=int, default=0, help="evaluate only the first N windows (0: all)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)

    torch.set_num_threads(args.threads)
    if args.official:
        model, unused = official_model(torch.load(args.official, map_location="cpu"))
    else:
        model = load_run(args.run)
        unused = []
    model.eval()
    windows = tdata.load_split(f"{args.data}/{args.part}")
    if args.limit:
        windows = windows[:args.limit]
    sdd = windows[0].class_ids[0] != tdata.NO_CLASS
    scale = 10.0 if sdd else 1.0
    runs = [evaluate(model, windows, args.seed + s, args.samples, scale, progress=not args.json)
            for s in range(args.seeds)]
    summary = summarize(runs)
    summary["unused_checkpoint_tensors"] = unused
    summary["per_seed"] = runs
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    if args.official:
        print(f"unused stored tensors: {', '.join(unused)}")
    print(f"{summary['windows']} windows, {summary['agents']} agents, K = {args.samples}, "
          f"seeds {args.seed}..{args.seed + args.seeds - 1}, i.i.d. per-step sampling, torch {torch.__version__}")
    for key in ("best_of_k.ade", "best_of_k.fde", "mean_of_k.ade", "mean_of_k.fde", "mean_traj.ade", "mean_traj.fde"):
        print(f"  {key:14s} {summary[key]:9.4f} +- {summary[key + '_std']:.4f}")
    print(f"  wall {summary['wall_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

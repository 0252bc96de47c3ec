"""Training of UniEdge on CPU, resumable (no training code was released; this recipe is ours).

    cd training && /usr/bin/python3 -m trajmicro_train.train_uniedge \
        --data ../../shared/data/eth-ucy/hotel --out checkpoints/uniedge_hotel

What follows the released checkpoint (args.json) and loaders:
  - the forward of trajmicro_train.uniedge, placeholder drawn afresh at every forward (⚑);
  - windows of the released training loader: 20 frames, single-agent windows kept, every window
    turned about the world origin by a multiple of 15 degrees and rounded to 4 decimals after;
  - SGD, lr 0.01, momentum 0.9, weight decay 1e-4, 128 windows per step, gradient-norm clip 10,
    MultiStepLR at the milestones (gamma 0.5, as our SGCN runs), best validation loss kept;
  - loss: the bivariate normal NLL of the true future displacements (train.bivariate_nll_terms),
    averaged over a window's agents and steps, then over the step's windows.
What is ours:
  - the goal during training is the agent's true last displacement (step 19 minus step 18), the
    quantity the published protocol's retrieval chooses its goal centre by; retrieval itself is
    too slow to run per training window here (docs/models.md);
  - an epoch visits every window once, in one rotation drawn per window and epoch, instead of all
    24 rotations: 24 of our epochs see as many windows as one released epoch;
  - validation: the val split's windows (one agent or more), unrotated, placeholder seeded per
    window so the number is comparable between epochs;
  - divergence: an epoch whose validation loss is at the NLL cap (every term capped, so no
    gradient is left and the run cannot recover by itself; UNIV's first run stuck there from its
    epoch 146) reloads best.pt, clears the momentum and halves the learning rate, recorded as
    "recovered" in that epoch's history line.

Progress: one line per epoch. Resume: rerun the same command; it continues from <out>/last.pt.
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
from .train import NLL_CAP, bivariate_nll_terms, end_epoch, load_last
from .uniedge import OBS_LEN, WIDTH, SceneBatch, UniEdge, scene_patch_edges

ROTATION_STEP_DEG = 15
ROTATIONS = 360 // ROTATION_STEP_DEG


def rotate_rounded(positions: np.ndarray, rotation: int) -> np.ndarray:
    """(N, 20, 2) float64 positions turned by rotation x 15 degrees about the origin, then rounded
    to 4 decimals as the released loader does (it rounds the raw file values after turning; ours
    are already rounded once, which moves a position by at most 5e-5 m more)."""
    if rotation == 0:
        return positions
    alpha = rotation * ROTATION_STEP_DEG * math.pi / 180
    turn = np.array([[math.cos(alpha), -math.sin(alpha)], [math.sin(alpha), math.cos(alpha)]])
    return np.around(positions @ turn.T, 4)


class PreparedWindow:
    """One window's model inputs (float32): observed positions, goal = true last displacement,
    target future displacements, and its six patches' edges."""

    def __init__(self, positions: np.ndarray):
        rel = np.zeros_like(positions)
        rel[:, 1:] = positions[:, 1:] - positions[:, :-1]
        self.observed = torch.from_numpy(positions[:, :OBS_LEN]).float()
        self.goal = torch.from_numpy(rel[:, -1]).float()
        self.target = torch.from_numpy(rel[:, OBS_LEN:]).float()  # (N, 12, 2)
        self.edges = scene_patch_edges(self.observed)

    @property
    def num_agents(self) -> int:
        return self.observed.shape[0]


def batch_loss(model: UniEdge, windows: List[PreparedWindow], placeholder: torch.Tensor) -> torch.Tensor:
    """Sum over the windows of each window's mean NLL."""
    batch = SceneBatch([w.observed for w in windows], [w.edges for w in windows])
    head = model.forward_batch(batch, torch.cat([w.goal for w in windows]), placeholder)  # (A, 12, 5)
    terms = bivariate_nll_terms(head, torch.cat([w.target for w in windows])).mean(dim=1)  # per agent
    per_window = torch.zeros(len(windows), dtype=terms.dtype).index_add_(0, batch.agent_scene, terms)
    sizes = torch.tensor([w.num_agents for w in windows], dtype=terms.dtype)
    return (per_window / sizes).sum().float()


def validation_loss(model: UniEdge, windows: List[PreparedWindow], batch_windows: int) -> float:
    total = 0.0
    with torch.no_grad():
        for first in range(0, len(windows), batch_windows):
            chunk = windows[first:first + batch_windows]
            draws = [torch.randn(w.num_agents, WIDTH, generator=torch.Generator().manual_seed(first + k))
                     for k, w in enumerate(chunk)]
            total += float(batch_loss(model, chunk, torch.cat(draws)))
    return total / len(windows)


def run(args) -> int:
    torch.set_num_threads(args.threads)
    os.makedirs(args.out, exist_ok=True)
    train_windows = tdata.load_split(os.path.join(args.data, "train"), min_agents=1)
    val = [PreparedWindow(w.positions) for w in tdata.load_split(os.path.join(args.data, "val"), min_agents=1)]

    torch.manual_seed(args.seed)
    model = UniEdge()
    optimizer = torch.optim.SGD(model.parameters(), lr=args.lr, momentum=args.momentum, weight_decay=args.weight_decay)
    scheduler = torch.optim.lr_scheduler.MultiStepLR(optimizer, milestones=args.milestones, gamma=0.5)
    history: List[Dict[str, float]] = []
    best = {"epoch": -1, "val_loss": float("inf")}
    start_epoch = 0
    last_path = os.path.join(args.out, "last.pt")
    if os.path.exists(last_path):
        state = load_last(last_path, model, optimizer, scheduler)
        torch.set_rng_state(state["torch_rng"])
        history, best, start_epoch = state["history"], state["best"], state["epoch"] + 1
        print(f"resuming {args.out} at epoch {start_epoch}", flush=True)
    with open(os.path.join(args.out, "config.json"), "w") as f:
        json.dump({**vars(args), "model": "uniedge", "train_windows": len(train_windows), "val_windows": len(val),
                   "train_agents": sum(w.num_agents for w in train_windows),
                   "ld_library_path": os.environ.get("LD_LIBRARY_PATH", "")}, f, indent=2)

    for epoch in range(start_epoch, args.epochs):
        began = time.time()
        rng = np.random.default_rng(args.seed * 100003 + epoch)
        rotations = rng.integers(0, ROTATIONS, size=len(train_windows))
        order = rng.permutation(len(train_windows))
        model.train()
        train_sum, steps, skipped, trained = 0.0, 0, 0, 0
        for first in range(0, len(order), args.batch_windows):
            chunk = [PreparedWindow(rotate_rounded(train_windows[i].positions, int(rotations[i])))
                     for i in order[first:first + args.batch_windows]]
            placeholder = torch.randn(sum(w.num_agents for w in chunk), WIDTH)
            optimizer.zero_grad()
            loss = batch_loss(model, chunk, placeholder) / len(chunk)
            loss.backward()
            grad_norm = torch.nn.utils.clip_grad_norm_(model.parameters(), args.clip_grad)
            if not (torch.isfinite(loss) and torch.isfinite(grad_norm)):
                skipped += 1  # a non-finite step would turn every parameter to NaN
                continue
            optimizer.step()
            train_sum += loss.item() * len(chunk)
            trained += len(chunk)
            steps += 1
            if args.max_steps and steps >= args.max_steps:
                break
        model.eval()
        val_loss = validation_loss(model, val, args.batch_windows)
        recovered = not val_loss < NLL_CAP - 1e-3 and os.path.exists(os.path.join(args.out, "best.pt"))
        if recovered:
            model.load_state_dict(torch.load(os.path.join(args.out, "best.pt"), map_location="cpu"))
            optimizer.state.clear()  # the momentum that carried the run off
            for group in optimizer.param_groups:
                group["lr"] *= 0.5
            print(f"epoch {epoch}: validation loss at the cap; reloaded best.pt (epoch {best['epoch']}), "
                  f"lr halved to {optimizer.param_groups[0]['lr']:.2e}", flush=True)
        scheduler.step()
        record = {"epoch": epoch, "train_loss": train_sum / max(trained, 1), "val_loss": val_loss,
                  "lr": optimizer.param_groups[0]["lr"], "steps": steps, "skipped_steps": skipped,
                  "seconds": time.time() - began, "recovered": recovered}
        best = end_epoch(args.out, args.epochs, model, optimizer, scheduler, history, best, record,
                         torch_rng=torch.get_rng_state())
    with open(os.path.join(args.out, "history.json"), "w") as f:
        json.dump({"history": history, "best": best}, f, indent=2)
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="train UniEdge")
    parser.add_argument("--data", required=True, help="split folder with train/ and val/")
    parser.add_argument("--out", required=True, help="run folder (checkpoints, history)")
    parser.add_argument("--epochs", type=int, default=400)
    parser.add_argument("--lr", type=float, default=0.01)
    parser.add_argument("--momentum", type=float, default=0.9)
    parser.add_argument("--weight-decay", type=float, default=1e-4)
    parser.add_argument("--batch-windows", type=int, default=128)
    parser.add_argument("--clip-grad", type=float, default=10.0)
    parser.add_argument("--milestones", type=int, nargs="*", default=[200, 400])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--max-steps", type=int, default=0, help="stop each epoch after this many steps (timing)")
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())

"""Training of SGCN / Multiclass-SGCN with the released recipe, resumable, on CPU.

    cd training && /usr/bin/python3 -m trajmicro_train.train --model sgcn \
        --data ../../shared/data/eth-ucy/eth --out runs/sgcn_eth --epochs 150

Recipe (the released Multiclass-SGCN train.py): Adam, lr 1e-4, 256 windows per optimizer step (the
mean of their per-window losses), gradient-norm clipping at 10, MultiStepLR at epochs 50 and 100
(gamma 0.5), 150 epochs, the checkpoint with the lowest validation loss is kept. Loss: the
bivariate normal negative log-likelihood of the true displacements, computed in log space (float64,
in a form that cannot overflow: see bivariate_nll) and capped at -log(1e-20) exactly where the
released code clamps the density at 1e-20 (so outliers beyond the cap carry no gradient, as
there). Deliberate differences, none changing the gradient of a finite step: windows of equal
agent count inside a step run as one batch (speed only); every window of the step counts (the
released loop drops the one at each step boundary); a step whose loss or gradient norm is not
finite is skipped and counted instead of writing NaN into every parameter.
ETH/UCY runs use lr 1e-3 (scripts/train-all.sh says why); the default here is the released 1e-4.

Progress: one line per epoch. Resume: rerun the same command; it continues from <out>/last.pt.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from collections import defaultdict
from typing import Dict, List, Tuple

import numpy as np
import torch

from . import data as tdata
from .model import MODELS, SGCN, features_from_window

NLL_CAP = -math.log(1e-20)
RHO_RAW_LIMIT = 20.0
# Recorded in each run's checkpoint and config.json (and so in the manifest). Runs started before
# the overflow-free form recorded nothing and used the float32 form.
NLL_FORM = "float64 overflow-free"
OLD_NLL_FORM = "float32"


def nll_history(recorded: str, start_epoch: int, epochs: int) -> str:
    """The NLL form(s) a resumed run has been trained with, once it reaches `epochs`."""
    if recorded.endswith(NLL_FORM) or start_epoch >= epochs:
        return recorded
    return f"{recorded} to epoch {start_epoch - 1}, then {NLL_FORM}"


def bivariate_nll(head: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """head (B, 12, N, 5), target (B, 12, N, 2) -> per-window mean NLL (B,), capped at NLL_CAP
    (see bivariate_nll_terms)."""
    return bivariate_nll_terms(head, target).mean(dim=(1, 2)).float()


def bivariate_nll_terms(head: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """head (..., 5), target (..., 2) -> the NLL of each displacement (...), float64, capped at
    NLL_CAP.

    The released density in log space, evaluated in float64 and in a form that cannot overflow
    for any finite head: the errors are standardised by multiplying with exp(-log_sigma) (a large
    log sigma underflows harmlessly instead of sigma overflowing to Inf), and
    log(1 - rho^2) = log(sech^2 r) = 2 (log 2 - |r| - log(1 + exp(-2|r|))) stays finite where
    tanh(r) rounds to +-1. r is limited to +-20 (tanh(20) is 1 in float64 too; beyond it the term
    z cosh^2(r) would overflow): a head that far out gets no gradient through r, as beyond the cap.
    The float32 form (sigma = exp(log_sigma), log(1 - tanh^2)) turned the SDD run's parameters
    to NaN in its fourth epoch: 0 * Inf in the backward of a capped entry.
    """
    h = head.double()
    t = target.double()
    log_sx, log_sy = h[..., 2], h[..., 3]
    r = torch.clamp(h[..., 4], -RHO_RAW_LIMIT, RHO_RAW_LIMIT)
    ux = (t[..., 0] - h[..., 0]) * torch.exp(-log_sx)
    uy = (t[..., 1] - h[..., 1]) * torch.exp(-log_sy)
    rho = torch.tanh(r)
    abs_r = torch.abs(r)
    log_one_minus = 2.0 * (math.log(2.0) - abs_r - torch.log1p(torch.exp(-2.0 * abs_r)))
    z = ux * ux + uy * uy - 2.0 * rho * ux * uy
    nll = math.log(2.0 * math.pi) + log_sx + log_sy + 0.5 * log_one_minus + 0.5 * z * torch.exp(-log_one_minus)
    return torch.clamp(nll, max=NLL_CAP)


class WindowTensors:
    """Model inputs and targets of a split, grouped by agent count for batching."""

    def __init__(self, windows: List[tdata.Window], class_features: bool):
        self.inputs: List[torch.Tensor] = []
        self.targets: List[torch.Tensor] = []
        self.sizes: List[int] = []
        for w in windows:
            rel = w.displacements()
            rel_obs = torch.from_numpy(rel[:, :tdata.OBS_LEN]).float()
            self.inputs.append(features_from_window(rel_obs, torch.from_numpy(w.class_ids.astype(np.int64)), class_features))
            self.targets.append(torch.from_numpy(rel[:, tdata.OBS_LEN:]).float().permute(1, 0, 2).contiguous())
            self.sizes.append(w.num_agents)

    def __len__(self) -> int:
        return len(self.inputs)

    def loss_sum(self, model: SGCN, indices) -> torch.Tensor:
        """Sum of per-window losses over `indices`, running equal-size windows as one batch."""
        groups: Dict[int, List[int]] = defaultdict(list)
        for i in indices:
            groups[self.sizes[i]].append(i)
        total = torch.zeros(())
        for members in groups.values():
            v = torch.stack([self.inputs[i] for i in members])
            target = torch.stack([self.targets[i] for i in members])
            total = total + bivariate_nll(model(v), target).sum()
        return total


def load_last(path: str, model, optimizer, scheduler) -> Dict:
    """Restores a run's last state in place; returns the whole record (history, best, epoch, ...)."""
    state = torch.load(path, map_location="cpu")
    model.load_state_dict(state["model"])
    optimizer.load_state_dict(state["optimizer"])
    scheduler.load_state_dict(state["scheduler"])
    return state


def save_last(path: str, model, optimizer, scheduler, history, best, epoch: int, **extra) -> None:
    """Writes the state a resumed run continues from, atomically (an interrupted write leaves the
    previous one)."""
    torch.save({"model": model.state_dict(), "optimizer": optimizer.state_dict(), "scheduler": scheduler.state_dict(),
                "history": history, "best": best, "epoch": epoch, **extra}, path + ".tmp")
    os.replace(path + ".tmp", path)


def end_epoch(out: str, epochs: int, model, optimizer, scheduler, history: List[Dict], best: Dict, record: Dict,
              **extra) -> Dict:
    """Records an epoch: its line in history, best.pt when the validation loss improved, the
    resumable last.pt (with `extra`), one progress line. Returns the best so far."""
    history.append(record)
    epoch, val_loss = record["epoch"], record["val_loss"]
    improved = val_loss < best["val_loss"]
    if improved:
        best = {"epoch": epoch, "val_loss": val_loss}
        torch.save(model.state_dict(), os.path.join(out, "best.pt"))
    save_last(os.path.join(out, "last.pt"), model, optimizer, scheduler, history, best, epoch, **extra)
    skipped = record["skipped_steps"]
    print(f"epoch {epoch:3d}/{epochs}  train {record['train_loss']:8.4f}  val {val_loss:8.4f}"
          f"{' *' if improved else '  '}  lr {record['lr']:.2e}  {record['seconds']:6.1f} s"
          f"{f'  ({skipped} non-finite steps skipped)' if skipped else ''}", flush=True)
    return best


def run(args) -> int:
    torch.set_num_threads(args.threads)
    class_features, mask = MODELS[args.model]
    os.makedirs(args.out, exist_ok=True)
    train_windows = tdata.load_split(os.path.join(args.data, "train"))
    val_windows = tdata.load_split(os.path.join(args.data, "val"))
    train = WindowTensors(train_windows, class_features)
    val = WindowTensors(val_windows, class_features)

    torch.manual_seed(args.seed)
    model = SGCN(class_features, mask)
    optimizer = torch.optim.Adam(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    scheduler = torch.optim.lr_scheduler.MultiStepLR(optimizer, milestones=args.milestones, gamma=0.5)
    history: List[Dict[str, float]] = []
    best = {"epoch": -1, "val_loss": float("inf")}
    start_epoch = 0
    last_path = os.path.join(args.out, "last.pt")
    config_path = os.path.join(args.out, "config.json")
    nll_form = NLL_FORM
    if os.path.exists(last_path):
        state = load_last(last_path, model, optimizer, scheduler)
        recorded = OLD_NLL_FORM
        if os.path.exists(config_path):
            with open(config_path) as f:
                recorded = json.load(f).get("nll", recorded)
        recorded = state.get("nll", recorded)
        history, best, start_epoch = state["history"], state["best"], state["epoch"] + 1
        print(f"resuming {args.out} at epoch {start_epoch}", flush=True)
        nll_form = nll_history(recorded, start_epoch, args.epochs)
    with open(config_path, "w") as f:
        json.dump({**vars(args), "train_windows": len(train), "val_windows": len(val), "nll": nll_form}, f, indent=2)

    for epoch in range(start_epoch, args.epochs):
        began = time.time()
        model.train()
        order = np.random.default_rng(args.seed * 100003 + epoch).permutation(len(train))
        train_sum, steps, skipped, trained_windows = 0.0, 0, 0, 0
        for first in range(0, len(order), args.batch_windows):
            chunk = order[first:first + args.batch_windows]
            optimizer.zero_grad()
            loss = train.loss_sum(model, chunk) / len(chunk)
            loss.backward()
            grad_norm = torch.nn.utils.clip_grad_norm_(model.parameters(), args.clip_grad)
            if not (torch.isfinite(loss) and torch.isfinite(grad_norm)):
                # A non-finite step would turn every parameter to NaN: drop it and count it.
                skipped += 1
                continue
            optimizer.step()
            train_sum += loss.item() * len(chunk)
            trained_windows += len(chunk)
            steps += 1
        model.eval()
        with torch.no_grad():
            val_loss = float(val.loss_sum(model, range(len(val)))) / len(val)
        scheduler.step()
        record = {"epoch": epoch, "train_loss": train_sum / max(trained_windows, 1), "val_loss": val_loss,
                  "lr": optimizer.param_groups[0]["lr"], "steps": steps, "skipped_steps": skipped,
                  "seconds": time.time() - began}
        best = end_epoch(args.out, args.epochs, model, optimizer, scheduler, history, best, record, nll=nll_form)
    with open(os.path.join(args.out, "history.json"), "w") as f:
        json.dump({"history": history, "best": best}, f, indent=2)
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="train SGCN / Multiclass-SGCN")
    parser.add_argument("--model", choices=sorted(MODELS), required=True)
    parser.add_argument("--data", required=True, help="split folder with train/ and val/")
    parser.add_argument("--out", required=True, help="run folder (checkpoints, history)")
    parser.add_argument("--epochs", type=int, default=150)
    parser.add_argument("--lr", type=float, default=1e-4)
    parser.add_argument("--batch-windows", type=int, default=256)
    parser.add_argument("--clip-grad", type=float, default=10.0)
    parser.add_argument("--weight-decay", type=float, default=0.0, help="Adam's L2 weight decay")
    parser.add_argument("--milestones", type=int, nargs="*", default=[50, 100])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=1)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())

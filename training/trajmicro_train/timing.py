"""Per-scene PyTorch CPU inference time of Multiclass-SGCN or UniEdge (eager, torch.no_grad), so
the C++ benchmarks can quote ratios measured in the same session on the same machine.

    cd training && /usr/bin/python3 -m trajmicro_train.timing [--model uniedge] [--json] [--repeats 200]

For n = 2, 4, 8, 16, 32, 64 agents (a deterministic synthetic scene), one thread and the default
thread count; reports the median and the 10th/90th percentile of `repeats` forwards after warm-up.
Weights: the official checkpoint when present (timing does not depend on their values). UniEdge's
scene puts the agents 1.5 m apart on a grid (every node has neighbours) with one forward's
placeholder; the BLAS library torch runs on is reported (Debian's default is the reference BLAS).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import time

import numpy as np
import torch

from . import philox, safetensors_io, uniedge
from .model import SGCN, features_from_window, load_official

HERE = os.path.dirname(os.path.abspath(__file__))
OFFICIAL = os.path.join(HERE, "..", "..", "..", "shared", "checkpoints", "multiclass-sgcn-sdd", "val_best.pth")
UNIEDGE = os.path.join(HERE, "..", "..", "..", "shared", "checkpoints", "uniedge-eth", "val_best.safetensors")
AGENT_COUNTS = (2, 4, 8, 16, 32, 64)


def scene(n: int) -> torch.Tensor:
    t = torch.arange(8, dtype=torch.float32)
    i = torch.arange(n, dtype=torch.float32).view(n, 1)
    rel = torch.stack([0.1 * torch.cos(0.3 * i + 0.05 * t), 0.1 * torch.sin(0.3 * i - 0.05 * t)], dim=-1)
    rel[:, 0] = 0
    classes = torch.arange(n) % 6
    return features_from_window(rel, classes, True)


def uniedge_scene(n: int):
    t = torch.arange(8, dtype=torch.float32).view(1, 8, 1)
    i = torch.arange(n, dtype=torch.float32)
    start = torch.stack([1.5 * (i % 8), 1.5 * torch.div(i, 8, rounding_mode="floor")], dim=-1).view(n, 1, 2)
    velocity = torch.stack([0.4 * torch.cos(0.7 * i), 0.4 * torch.sin(0.7 * i)], dim=-1).view(n, 1, 2)
    positions = start + velocity * t
    return positions, velocity.view(n, 2) * 0.5, torch.from_numpy(philox.placeholder(0, 0, n))


def blas_library() -> str:
    """The libblas.so.3 this process mapped (Debian's alternatives pick it)."""
    try:
        with open("/proc/self/maps") as f:
            names = {line.split()[-1] for line in f if "blas" in line}
        return ", ".join(sorted(os.path.realpath(n) for n in names)) or "none mapped"
    except OSError:
        return "unknown"


def time_forward(model, inputs, repeats: int) -> dict:
    with torch.no_grad():
        for _ in range(max(5, repeats // 10)):
            model(*inputs)
        samples = []
        for _ in range(repeats):
            began = time.perf_counter()
            model(*inputs)
            samples.append(time.perf_counter() - began)
    s = np.array(samples) * 1e3
    return {"median_ms": float(np.median(s)), "p10_ms": float(np.percentile(s, 10)),
            "p90_ms": float(np.percentile(s, 90))}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="PyTorch per-scene inference timing")
    parser.add_argument("--model", choices=("mcsgcn", "uniedge"), default="mcsgcn")
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--one-thread", action="store_true", help="time one thread only (the C++ comparison)")
    args = parser.parse_args(argv)

    weights = "random init"
    if args.model == "uniedge":
        model = uniedge.UniEdge().eval()
        if os.path.isfile(UNIEDGE):
            tensors, _ = safetensors_io.load(UNIEDGE)
            uniedge.load_official(model, {k: torch.from_numpy(v.copy()) for k, v in tensors.items()})
            weights = "official uniedge-eth"
        make_inputs = uniedge_scene
    else:
        model = SGCN(True, "adaptive").eval()
        if os.path.isfile(OFFICIAL):
            load_official(model, torch.load(OFFICIAL, map_location="cpu"))
            weights = "official multiclass-sgcn-sdd"
        make_inputs = lambda n: (scene(n),)  # noqa: E731
    default_threads = os.cpu_count() or 1
    rows = []
    for threads in (1,) if args.one_thread else (1, default_threads):
        torch.set_num_threads(threads)
        for n in AGENT_COUNTS:
            rows.append({"threads": threads, "agents": n, **time_forward(model, make_inputs(n), args.repeats)})
    info = {"model": args.model, "torch": torch.__version__, "machine": platform.processor() or platform.machine(),
            "cpus": default_threads, "weights": weights, "blas": blas_library(), "repeats": args.repeats,
            "results": rows}
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(f"torch {info['torch']}, {info['cpus']} CPUs, {weights}, BLAS {info['blas']}, {args.repeats} forwards each")
    print(f"{'threads':>7} {'agents':>6} {'median ms':>10} {'p10 ms':>8} {'p90 ms':>8}")
    for r in rows:
        print(f"{r['threads']:7d} {r['agents']:6d} {r['median_ms']:10.3f} {r['p10_ms']:8.3f} {r['p90_ms']:8.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

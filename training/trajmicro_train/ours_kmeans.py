"""core's k-means (goals::kmeans, goals::kmeans_large, goals::goal_hypotheses) in numpy, bit for
bit: k-means++ seeding with our Philox draws, Lloyd iterations, several inits, and the hypotheses
ordered by cluster size. Every operation is an IEEE float32 one in the C++'s order (sums in index
order: np.cumsum, never np.sum, whose pairwise order differs). tests/golden/kmeans (written by
`python3 -m trajmicro_train.ours_kmeans`) holds its results on fixed inputs, with those of the
float32 retrieval's det::exp and soft-DTW ports, and the C++ tests CoreKMeans.EqualsTheNumpyPort
and CoreKMeans.RetrievalArithmeticEqualsTheNumpyPort check that the C++ gives the same bits.
"""
from __future__ import annotations

import json
import os
import sys

import numpy as np

from .golden_files import single_file_main
from .philox import philox4x32_10, uniform_co

f32 = np.float32


def _draw(seed: int, centre: int, trial: int, init: int) -> np.ndarray:
    return philox4x32_10(np.array([centre, trial, init, 0], dtype=np.uint32), seed)


def _sq(px: np.ndarray, py: np.ndarray, cx, cy) -> np.ndarray:
    dx = px - f32(cx)
    dy = py - f32(cy)
    return dx * dx + dy * dy


def _running_total(v: np.ndarray) -> np.float32:
    return np.cumsum(v, dtype=f32)[-1]


def _seed_centres(px, py, k: int, seed: int, init: int):
    n = px.shape[0]
    trials = 2 + sum(1 for t in (3, 8, 21, 55) if k >= t)
    first = int((np.uint64(_draw(seed, 0, 0, init)[0] >> np.uint32(8)) * np.uint64(n)) >> np.uint64(24))
    cx, cy = [px[first]], [py[first]]
    nearest = _sq(px, py, cx[0], cy[0])
    total = _running_total(nearest)
    for c in range(1, k):
        best, best_total, best_nearest = -1, f32(np.inf), None
        for trial in range(trials):
            target = uniform_co(_draw(seed, c, trial, init)[0:1])[0] * total
            running = np.cumsum(nearest, dtype=f32)
            reached = np.nonzero(running >= target)[0]
            candidate = int(reached[0]) if reached.size else n - 1
            d = _sq(px, py, px[candidate], py[candidate])
            candidate_nearest = np.where(d < nearest, d, nearest)
            candidate_total = _running_total(candidate_nearest)
            if candidate_total < best_total or best < 0:
                best, best_total, best_nearest = candidate, candidate_total, candidate_nearest
        cx.append(px[best])
        cy.append(py[best])
        nearest, total = best_nearest, best_total
    return np.array(cx, dtype=f32), np.array(cy, dtype=f32)


def _nearest(px, py, cx, cy) -> np.ndarray:
    d = np.stack([_sq(px, py, cx[c], cy[c]) for c in range(cx.shape[0])], axis=1)
    return np.argmin(d, axis=1)  # ties to the lower index, as the C++'s strict '<'


def _run(px, py, k: int, seed: int, init: int, max_iterations: int):
    cx, cy = _seed_centres(px, py, k, seed, init)
    owner = np.full(px.shape[0], -1)
    for _ in range(max_iterations):
        new = _nearest(px, py, cx, cy)
        changed = bool(np.any(new != owner))
        owner = new
        if not changed:
            break
        for c in range(k):
            mine = owner == c
            if mine.any():
                m = f32(int(mine.sum()))
                cx[c] = np.cumsum(px[mine], dtype=f32)[-1] / m
                cy[c] = np.cumsum(py[mine], dtype=f32)[-1] / m
    near = _nearest(px, py, cx, cy)
    inertia = _running_total(_sq(px, py, cx[near], cy[near]))
    return cx, cy, inertia


def kmeans(points: np.ndarray, k: int, seed: int = 0, max_iterations: int = 100, inits: int = 1):
    """points (n, 2) float32 -> (centres (k, 2) float32, assignment (n,)) as goals::kmeans gives them."""
    px = np.ascontiguousarray(points[:, 0], dtype=f32)
    py = np.ascontiguousarray(points[:, 1], dtype=f32)
    best = None
    for init in range(inits):
        cx, cy, inertia = _run(px, py, k, seed, init, max_iterations)
        if best is None or inertia < best[2]:
            best = (cx.copy(), cy.copy(), inertia)
    cx, cy, _ = best
    return np.stack([cx, cy], axis=1), _nearest(px, py, cx, cy)


def goal_hypotheses(finals: np.ndarray, k: int, seed: int = 0):
    """goals::goal_hypotheses on the retrieved entries' final steps: (centres by cluster size, largest
    first, ties in centre order; their sizes)."""
    centres, owner = kmeans(finals, k, seed)
    sizes = np.bincount(owner, minlength=k)
    order = sorted(range(k), key=lambda c: -sizes[c])  # stable: equal sizes keep centre order
    return centres[order], sizes[order]


OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "golden", "kmeans", "cases.json")


def _hex(v) -> str:
    return float(np.float32(v)).hex()


def golden_cases() -> dict:
    rng = np.random.default_rng(2026)
    cases = []
    for n, k, inits, seed in ((100, 20, 1, 0), (100, 5, 1, 3), (37, 7, 1, 11), (1000, 20, 10, 5)):
        points = (rng.normal(size=(n, 2)) * 1.5).astype(f32)
        centres, _ = kmeans(points, k, seed, 300 if n > 256 else 100, inits)
        cases.append({"k": k, "inits": inits, "seed": seed, "max_iterations": 300 if n > 256 else 100,
                      "points": [_hex(v) for v in points.reshape(-1)], "centres": [_hex(v) for v in centres.reshape(-1)]})
    # det::exp and goals::soft_dtw as the float32 retrieval ports them (philox.det_exp,
    # uniedge_goals.soft_dtw_f32): the C++ test checks the same bits.
    from .philox import det_exp
    from .uniedge_goals import soft_dtw_f32
    x = np.concatenate([np.linspace(-110, 90, 401), rng.normal(size=200) * 5]).astype(f32)
    a = (rng.normal(size=(6, 8, 2)) * 2).astype(f32)
    b = (rng.normal(size=(6, 8, 2)) * 2).astype(f32)
    sdtw = soft_dtw_f32(a, b, 2.0)
    return {"generator": "training/trajmicro_train/ours_kmeans.py", "cases": cases,
            "det_exp": {"x": [_hex(v) for v in x], "y": [_hex(v) for v in det_exp(x)]},
            "soft_dtw": {"gamma": 2.0, "a": [_hex(v) for v in a.reshape(-1)], "b": [_hex(v) for v in b.reshape(-1)],
                         "value": [_hex(v) for v in sdtw]}}


def main(argv=None) -> int:
    return single_file_main("write or check tests/golden/kmeans/cases.json", OUT,
                            lambda: json.dumps(golden_cases(), indent=0) + "\n", argv)


if __name__ == "__main__":
    sys.exit(main())

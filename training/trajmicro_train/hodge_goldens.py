"""Goldens of the Hodge-Laguerre basis (uniedge.laguerre_basis, PyTorch) on random sparse edge
graphs: tests/golden/hodge-laguerre/cases.json. The C++ test KernelHodgeLaguerre.MatchesPyTorch
runs kernels::ref::hodge_laguerre on the same inputs and compares. The graphs are compressed rows
(entries of a row ascending, sources drawn with repeats, some rows empty), so PyTorch's index_add_
visits each row's entries in the kernel's order.

  python3 -m trajmicro_train.hodge_goldens [--check]
"""
from __future__ import annotations

import json
import os
import sys

import numpy as np
import torch

from .golden_files import single_file_main
from .uniedge import laguerre_basis

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "golden", "hodge-laguerre",
                   "cases.json")

# (edges, width, terms, maximum entries per row)
SHAPES = ((1, 8, 2, 1), (5, 16, 3, 4), (12, 8, 4, 6), (24, 16, 5, 8), (7, 24, 1, 3), (16, 128, 3, 10))


def golden_cases():
    rng = np.random.default_rng(2026)
    cases = []
    for count, width, terms, degree in SHAPES:
        rows, sources = [0], []
        for _ in range(count):
            k = int(rng.integers(0, degree + 1))
            sources += [int(s) for s in rng.integers(0, count, size=k)]
            rows.append(len(sources))
        weights = rng.uniform(-1.0, 1.0, size=len(sources)).astype(np.float32)
        x = rng.uniform(-2.0, 2.0, size=(count, width)).astype(np.float32)
        dst = torch.tensor([e for e in range(count) for _ in range(rows[e + 1] - rows[e])], dtype=torch.long)
        graph = (dst, torch.tensor(sources, dtype=torch.long), torch.from_numpy(weights))
        basis = laguerre_basis(torch.from_numpy(x), graph, terms)
        cases.append({
            "edges": count, "width": width, "terms": terms, "rows": rows, "sources": sources,
            "weights": [float(w) for w in weights], "x": [float(v) for v in x.reshape(-1)],
            "basis": [float(v) for t in basis for v in t.numpy().reshape(-1)],
        })
    return {"generator": "training/trajmicro_train/hodge_goldens.py", "cases": cases}


def main(argv=None) -> int:
    torch.set_num_threads(1)
    return single_file_main("write or check tests/golden/hodge-laguerre/cases.json", OUT,
                            lambda: json.dumps(golden_cases(), indent=0) + "\n", argv)


if __name__ == "__main__":
    sys.exit(main())

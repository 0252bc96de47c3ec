"""How far a golden's float32 TCN output is from a float64 evaluation of the same stage.

    cd training && /usr/bin/python3 -m trajmicro_train.tcn_precision mcsgcn_sdd-ours/test_largest_n26 \
        ../weights/mcsgcn_sdd.safetensors --element 18987

Feeds the golden's own float32 `gcn_fused` to the TCN in float64 and prints, as a fraction of the
golden rule's allowance (1e-5 |golden| + 1e-6), the worst distance of the golden's float32
`tcn_output` from it, and at --element the float64 value and the golden's. Used for the finding
in docs/results.md ("Golden sets: every set checked, one finding").
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np
import torch

from . import safetensors_io
from .goldens import OUT, TOLERANCE
from .model import SGCN


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scene", help="<set>/<scene> under tests/golden")
    parser.add_argument("weights", help="the set's safetensors weights (our names)")
    parser.add_argument("--element", type=int, default=0)
    args = parser.parse_args(argv)
    golden, _ = safetensors_io.load(os.path.join(OUT, args.scene + ".safetensors"))
    weights, _ = safetensors_io.load(args.weights)
    class_features = golden["input"].shape[-1] > 3
    model = SGCN(class_features=class_features, mask="adaptive" if class_features else "fixed")
    model.load_state_dict({k: torch.from_numpy(v.copy()) for k, v in weights.items()})
    model = model.double().eval()
    x = torch.from_numpy(golden["gcn_fused"].astype(np.float64)).permute(0, 2, 1, 3)
    with torch.no_grad():
        f = model.tcn[0](x)
        for layer in model.tcn[1:]:
            f = layer(f) + f
    exact = f.numpy().reshape(-1)
    got = golden["tcn_output"].reshape(-1).astype(np.float64)
    allowance = TOLERANCE["relative"] * np.abs(got) + TOLERANCE["absolute_floor"]
    ratio = np.abs(got - exact) / allowance
    e = args.element
    print(f"golden float32 tcn_output vs float64: worst {ratio.max():.3f} of the allowance at element {ratio.argmax()}")
    print(f"element {e}: float64 {exact[e]:.10f}, golden float32 {got[e]:.10f}, distance {abs(got[e] - exact[e]):.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

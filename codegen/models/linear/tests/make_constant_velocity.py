#!/usr/bin/env python3
"""Writes constant_velocity.{safetensors,json}: the linear family's test model, set by hand (not
trained). Every future step's mean is the last observed displacement (dx_7, dy_7), i.e. the
constant-velocity baseline, with log sigma = log(0.1 (p + 1)) per step p and rho = 0. Run from
this folder; the output is deterministic (stdlib only: tensors in name order, sorted JSON)."""
import hashlib
import json
import math
import struct

PRED, OBS, FLOATS = 12, 8, 5
OUT, IN = PRED * FLOATS, 2 * OBS

weight = [0.0] * (OUT * IN)  # (60, 16), row-major
bias = [0.0] * OUT
for p in range(PRED):
    weight[(p * FLOATS + 0) * IN + 2 * (OBS - 1)] = 1.0  # mean dx = dx_7
    weight[(p * FLOATS + 1) * IN + 2 * (OBS - 1) + 1] = 1.0  # mean dy = dy_7
    bias[p * FLOATS + 2] = bias[p * FLOATS + 3] = math.log(0.1 * (p + 1))

tensors = {"head.bias": ([OUT], bias), "head.weight": ([OUT, IN], weight)}
header, chunks, offset = {}, [], 0
for name in sorted(tensors):
    shape, values = tensors[name]
    raw = struct.pack("<%df" % len(values), *values)
    header[name] = {"dtype": "F32", "shape": shape, "data_offsets": [offset, offset + len(raw)]}
    chunks.append(raw)
    offset += len(raw)
text = json.dumps(header, sort_keys=True, separators=(",", ":")).encode()
text += b" " * (-len(text) % 8)
blob = struct.pack("<Q", len(text)) + text + b"".join(chunks)
with open("constant_velocity.safetensors", "wb") as f:
    f.write(blob)
spec = {
    "format": "trajmicro-model-spec",
    "version": 1,
    "model": "linear-displacement",
    "config": {"obs_len": OBS, "pred_len": PRED},
    "coordinate_divisor": 1.0,
    "weights": "constant_velocity.safetensors",
    "sha256": hashlib.sha256(blob).hexdigest(),
    "tensors": {name: shape for name, (shape, _) in sorted(tensors.items())},
    "source": "set by hand in make_constant_velocity.py: the constant-velocity baseline as a linear layer (a test model)",
    # No training data: the bound any step between two in-range points can reach.
    "input_range": {"max_step": 2.0e6, "source": "a test model with no training data: any step of an in-range scene"},
}
with open("constant_velocity.json", "w") as f:
    json.dump(spec, f, indent=2, sort_keys=True)
    f.write("\n")

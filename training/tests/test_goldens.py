"""The committed goldens are what the generator writes, and they are self-consistent."""
import hashlib
import json
import os
import subprocess
import sys

import numpy as np
import pytest
import torch

from conftest import OFFICIAL_SDD, PROJECT, TRAINING
from trajmicro_train import safetensors_io
from trajmicro_train.model import SGCN, load_official

GOLDEN = os.path.join(PROJECT, "tests", "golden")
have_official = pytest.mark.skipif(not os.path.isfile(OFFICIAL_SDD), reason="official checkpoint absent")


def test_safetensors_roundtrip_is_deterministic():
    tensors = {"b": np.arange(6, dtype=np.float32).reshape(2, 3), "a": np.array([-1, 7], dtype=np.int32)}
    blob = safetensors_io.dumps(tensors, {"k": "v"})
    assert blob == safetensors_io.dumps(dict(reversed(list(tensors.items()))), {"k": "v"})
    back, meta = safetensors_io.loads(blob)
    assert meta == {"k": "v"}
    for k in tensors:
        np.testing.assert_array_equal(back[k], tensors[k])
    with pytest.raises(ValueError):
        safetensors_io.loads(blob[:20])


def test_index_lists_every_file_with_its_hash():
    with open(os.path.join(GOLDEN, "index.json")) as f:
        index = json.load(f)
    sizes = {s["num_agents"] for s in index["sets"][0]["scenes"]}
    assert {2, 26, 64} <= sizes
    for scene in [s for gset in index["sets"] for s in gset["scenes"]]:
        with open(os.path.join(GOLDEN, scene["file"]), "rb") as f:
            assert hashlib.sha256(f.read()).hexdigest() == scene["sha256"], scene["name"]


@have_official
def test_regenerating_reproduces_the_same_bytes():
    result = subprocess.run([sys.executable, "-m", "trajmicro_train.goldens", "--check"], cwd=TRAINING,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


@have_official
def test_stored_input_reproduces_stored_output():
    torch.set_num_threads(1)
    model = SGCN(True, "adaptive").eval()
    load_official(model, torch.load(OFFICIAL_SDD, map_location="cpu"))
    tensors, _ = safetensors_io.load(os.path.join(GOLDEN, "mcsgcn-sdd-official", "synthetic_coincident_agents.safetensors"))
    with torch.no_grad():
        out = model(torch.from_numpy(tensors["input"]))
    np.testing.assert_array_equal(out.numpy(), tensors["output"])

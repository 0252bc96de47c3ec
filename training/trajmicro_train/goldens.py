"""Golden vectors for the C++ tests: model input and every intermediate of the PyTorch reference.

    cd training && /usr/bin/python3 -m trajmicro_train.goldens            # writes ../tests/golden/
    cd training && /usr/bin/python3 -m trajmicro_train.goldens --check    # regenerates, compares bytes

Sets: the official Multiclass-SGCN SDD checkpoint and the SGCN authors' ETH checkpoint, then each
model of ours in weights/ (its spec names its dataset). Scenes per set: real test windows (the smallest, the largest and two sizes in
between) and synthetic edge cases built from formulas, not RNG (two agents, a stationary agent,
two agents at identical positions; a crowd of 64 agents in the official set, of 32 in the first
set of ours of each model kind). Each scene is
one .safetensors file holding
  input                (T, N, 9)  the model input V: (t + 1, dx, dy, class one-hot)
  positions            (N, 20, 2) float32 positions in model units (observed 8 + true future 12)
  class_ids            (N,) int32
and every intermediate the model records (see SGCN.forward) but the mask logits, plus `output`
(12, N, 5). index.json
names, per set, the model family (the C++ tests of each family take its sets), the model, the
weights file and its sha256, each scene's source and sha256, and the tolerances the C++ side must
meet. One thread, deterministic algorithms, PyTorch's AVX2 kernels
(pinned below): on any x86-64 machine with AVX2 the bytes reproduce exactly.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import sys
from typing import Dict, List, Tuple

import numpy as np

# PyTorch and oneDNN pick their CPU kernels at run time (AVX-512 where the CPU has it), and the
# kernels round differently: bytes made on one CPU did not reproduce on another. Pinned to the
# AVX2 paths, before torch is imported, so that every x86-64 machine with AVX2 gives the same bytes.
os.environ.setdefault("ATEN_CPU_CAPABILITY", "avx2")
os.environ.setdefault("DNNL_MAX_CPU_ISA", "AVX2")
import torch  # noqa: E402

from . import data as tdata
from . import safetensors_io
from .model import SGCN, features_from_window, load_official

HERE = os.path.dirname(os.path.abspath(__file__))
PROJECT = os.path.dirname(os.path.dirname(HERE))
SHARED = os.path.join(PROJECT, "..", "shared")
OFFICIAL = os.path.join(SHARED, "checkpoints", "multiclass-sgcn-sdd", "val_best.pth")
OUT = os.path.join(PROJECT, "tests", "golden")
SET_NAME = "mcsgcn-sdd-official"
# Models of ours that get goldens: one per model kind is enough to pin each C++ code path (fixed and
# adaptive mask); the other trained weights are checked through their evaluation numbers.
OUR_GOLDEN_MODELS = ("sgcn_eth", "mcsgcn_sdd")
# Sets whose C++-vs-PyTorch stage check is run and printed but not asserted, with the measured reason
# (docs/results.md, "Float reference against the PyTorch goldens"). The generated code's bit-exactness
# with the C++ float reference is asserted on every set regardless.
NOT_ASSERTED = {
    "mcsgcn_sdd-ours": "tcn_output alone differs from PyTorch by up to 1.14x the rule: float32 rounding of "
                       "both sides (each within 0.87x of the rule from a float64 evaluation of the same stage)",
}
TOLERANCE = {"relative": 1e-5, "absolute_floor": 1e-6,
             "note": "|cpp - golden| <= relative * |golden| + absolute_floor, per element"}


def sha256_file(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def synthetic_window(name: str) -> tdata.Window:
    """Edge-case scenes in SDD model units (pixels / 10), built from closed-form tracks."""
    t = np.arange(tdata.SEQ_LEN, dtype=np.float64)
    tracks: List[np.ndarray] = []
    classes: List[int] = []
    ped, biker, car = (tdata.SDD_CLASSES.index(c) for c in ("Pedestrian", "Biker", "Car"))
    if name == "two_agents":
        tracks = [np.stack([10 + 0.12 * t, 20 + 0.0 * t], -1), np.stack([14 - 0.1 * t, 20.5 + 0.01 * t], -1)]
        classes = [ped, biker]
    elif name == "stationary_agent":
        tracks = [np.stack([30 + 0 * t, 40 + 0 * t], -1), np.stack([25 + 0.3 * t, 38 + 0.05 * t], -1),
                  np.stack([35 - 0.2 * t, 44 - 0.1 * t], -1)]
        classes = [ped, car, ped]
    elif name == "coincident_agents":
        shared_track = np.stack([50 + 0.1 * t, 60 + 0.08 * t], -1)
        tracks = [shared_track, shared_track.copy(), np.stack([52 - 0.05 * t, 61 + 0 * t], -1)]
        classes = [ped, ped, biker]
    elif name in ("crowd_64", "crowd_32"):
        for i in range(int(name.split("_")[1])):
            row, col = divmod(i, 8)
            angle = 2 * math.pi * i / 64
            speed = 0.05 + 0.01 * (i % 7)
            curve = 0.002 * ((i % 5) - 2)
            x = 5 * col + speed * math.cos(angle) * t + curve * t * t
            y = 5 * row + speed * math.sin(angle) * t - curve * t * t
            tracks.append(np.stack([x, y], -1))
            classes.append(i % len(tdata.SDD_CLASSES))
    else:
        raise KeyError(name)
    positions = np.round(np.stack(tracks), 4)
    return tdata.Window(file=f"synthetic:{name}", start_index=0, start_frame=0.0,
                        agent_ids=np.arange(len(tracks), dtype=np.int64),
                        class_ids=np.array(classes, dtype=np.int8), positions=positions)


def pick_real_windows(windows: List[tdata.Window]) -> List[Tuple[str, int]]:
    """The smallest and the largest window, and the first windows of the sizes a quarter and half way
    up the list of distinct sizes (small, so the golden set stays a few MB)."""
    sizes = np.array([w.num_agents for w in windows])
    picks = [("smallest", int(np.argmin(sizes))), ("largest", int(np.argmax(sizes)))]
    distinct = sorted(set(sizes.tolist()) - {int(sizes.min()), int(sizes.max())})
    for n in sorted({distinct[len(distinct) // 4], distinct[len(distinct) // 2]} if distinct else set()):
        picks.append((f"n{n}", int(np.flatnonzero(sizes == n)[0])))
    return picks


def scene_tensors(model: SGCN, window: tdata.Window) -> Dict[str, np.ndarray]:
    rel = window.displacements()
    rel_obs = torch.from_numpy(rel[:, :tdata.OBS_LEN]).float()
    classes = torch.from_numpy(window.class_ids.astype(np.int64))
    v = features_from_window(rel_obs, classes, model.class_features)
    inter: Dict[str, torch.Tensor] = {}
    with torch.no_grad():
        model(v, inter)
    # The pre-sigmoid mask logits are not stored: they are not among docs/models.md's named steps and
    # would add a fifth (T, 4, N, N) map per scene (the 64-agent scene alone would grow by 0.5 MB).
    tensors = {name: value.numpy().astype(np.float32) for name, value in inter.items()
               if not name.startswith("mask_logits")}
    tensors["input"] = v.numpy()
    tensors["positions"] = window.positions.astype(np.float32)
    tensors["class_ids"] = window.class_ids.astype(np.int32)
    return tensors


def write_or_compare(out_dir: str, rel_path: str, blob: bytes, check: bool) -> int:
    """Writes one scene file, or (check) compares it with the file and prints the verdict; 1 for a
    difference."""
    path = os.path.join(out_dir, rel_path)
    if check:
        same = os.path.exists(path) and open(path, "rb").read() == blob
        print(f"{'same' if same else 'DIFFERENT'}  {rel_path}")
        return 0 if same else 1
    with open(path, "wb") as f:
        f.write(blob)
    return 0


UNIEDGE_SET = "uniedge-eth-official"
UNIEDGE_CHECKPOINT = os.path.join(SHARED, "checkpoints", "uniedge-eth", "val_best.safetensors")
UNIEDGE_PLACEHOLDER_SEED = 0


def uniedge_synthetic_window(name: str) -> tdata.Window:
    """UniEdge's edge cases, in metres: an agent without edges (2.5 m a step, 10 m from the others:
    its nodes get the GAT bias alone), six agents within 2 m of each other at every step (every
    node pair an edge), two agents on one track, and a 64-agent crowd on a 1.5 m grid."""
    t = np.arange(tdata.SEQ_LEN, dtype=np.float64)
    if name == "isolated_agent":
        tracks = [np.stack([1 + 0.3 * t, 2 + 0.05 * t], -1), np.stack([1.6 + 0.28 * t, 2.5 + 0.04 * t], -1),
                  np.stack([20 + 2.5 * t, -10 + 0 * t], -1)]
    elif name == "all_within_2m":
        tracks = [np.stack([0.3 * (i % 3) + 0.02 * t, 0.4 * (i // 3) + 0.01 * (i - 2) * t], -1) for i in range(6)]
    elif name == "coincident_agents":
        shared_track = np.stack([5 + 0.4 * t, 6 + 0.1 * t], -1)
        tracks = [shared_track, shared_track.copy(), np.stack([6 - 0.3 * t, 6.5 + 0 * t], -1)]
    elif name == "crowd_64":
        tracks = []
        for i in range(64):
            row, col = divmod(i, 8)
            angle = 2 * math.pi * i / 64
            speed = 0.2 + 0.05 * (i % 7)
            tracks.append(np.stack([1.5 * col + speed * math.cos(angle) * t,
                                    1.5 * row + speed * math.sin(angle) * t], -1))
    else:
        raise KeyError(name)
    positions = np.round(np.stack(tracks), 4)
    n = len(tracks)
    return tdata.Window(file=f"synthetic:{name}", start_index=0, start_frame=0.0,
                        agent_ids=np.arange(n, dtype=np.int64), class_ids=np.full(n, tdata.NO_CLASS, dtype=np.int8),
                        positions=positions)


def uniedge_scene_tensors(model, window: tdata.Window, scene_index: int) -> Dict[str, np.ndarray]:
    """Inputs (positions, goals = the true last displacement, the placeholder draw keyed by
    (UNIEDGE_PLACEHOLDER_SEED, scene index, agent)) and every intermediate the C++ float reference
    names (codegen/models/uniedge/include/trajmicro/models/uniedge/reference.hpp)."""
    from . import philox
    from .uniedge import norm2, step_angles
    n = window.num_agents
    positions = torch.from_numpy(window.positions[:, :tdata.OBS_LEN]).float()
    goals = torch.from_numpy(window.positions[:, -1] - window.positions[:, -2]).float()
    placeholder = torch.from_numpy(philox.placeholder(UNIEDGE_PLACEHOLDER_SEED, scene_index, n))
    inter: Dict[str, object] = {}
    with torch.no_grad():
        output = model(positions, goals, placeholder, inter)
        u = inter["u"]
        motion = torch.stack([norm2(u), step_angles(u), u[..., 0], u[..., 1]], dim=-1)
    tensors = {"positions": window.positions.astype(np.float32), "goals": goals.numpy(),
               "placeholder": placeholder.numpy(), "motion": motion.numpy(), "tokens": inter["tokens"].numpy(),
               "encoded": inter["encoded"].numpy(), "output": output.numpy()}
    for p, patch in enumerate(inter["patches"]):
        src, dst = patch["edges"][0].numpy(), patch["edges"][1].numpy()
        rows = np.searchsorted(src, np.arange(n * 3 + 1), side="left").astype(np.float32)
        tensors[f"patch{p}.rows"] = rows
        tensors[f"patch{p}.neighbours"] = dst.astype(np.float32)
        tensors[f"patch{p}.gat"] = patch["gat"].numpy()
        tensors[f"patch{p}.fused"] = patch["fused"].numpy()
    return {k: np.ascontiguousarray(v, dtype=np.float32) for k, v in tensors.items()}


def uniedge_set_entry(out_dir: str, check: bool):
    """The UniEdge ETH checkpoint's set: (index entry, mismatches, bytes)."""
    from .uniedge import UniEdge, load_official as load_uniedge
    tensors, _ = safetensors_io.load(UNIEDGE_CHECKPOINT)
    model = UniEdge().eval()
    unused = load_uniedge(model, {k: torch.from_numpy(v.copy()) for k, v in tensors.items()})
    data = os.path.join(SHARED, "data", "eth-ucy", "eth")
    windows = tdata.load_split(os.path.join(data, "test"))
    scenes = []
    for label, index_in_split in pick_real_windows(windows):
        w = windows[index_in_split]
        scenes.append((f"test_{label}_n{w.num_agents}", w,
                       {"dataset": "data/eth-ucy/eth", "split": "test", "window_index": index_in_split, "file": w.file,
                        "start_index": w.start_index, "coordinate_divisor": 1.0}))
    for name in ("isolated_agent", "all_within_2m", "coincident_agents", "crowd_64"):
        scenes.append((f"synthetic_{name}", uniedge_synthetic_window(name),
                       {"synthetic": name, "generator": "trajmicro_train.goldens.uniedge_synthetic_window"}))
    os.makedirs(os.path.join(out_dir, UNIEDGE_SET), exist_ok=True)
    entry = {"name": UNIEDGE_SET, "family": "uniedge", "model": "uniedge",
             "spec": "codegen/specs/uniedge_eth_official.json",
             "config": {}, "inputs": {"goals": "the true last displacement (positions[19] - positions[18])",
                                      "placeholder": f"philox.placeholder({UNIEDGE_PLACEHOLDER_SEED}, scene index, n)"},
             "weights": {"path": "../shared/checkpoints/uniedge-eth/val_best.safetensors",
                         "sha256": sha256_file(UNIEDGE_CHECKPOINT), "unused_tensors": unused},
             "units": "meters", "scenes": []}
    mismatches, total = 0, 0
    for k, (name, window, source) in enumerate(scenes):
        blob = safetensors_io.dumps(uniedge_scene_tensors(model, window, k), {"scene": name, "model": "uniedge"})
        rel_path = f"{UNIEDGE_SET}/{name}.safetensors"
        mismatches += write_or_compare(out_dir, rel_path, blob, check)
        entry["scenes"].append({"name": name, "file": rel_path, "num_agents": window.num_agents, "source": source,
                                "scene_index": k, "sha256": hashlib.sha256(blob).hexdigest(), "bytes": len(blob)})
        total += len(blob)
    return entry, mismatches, total


def official_set(name: str, checkpoint_dir: str, model: str, data: str, divisor: float, crowd: bool, spec: str,
                 units: str) -> dict:
    checkpoint = os.path.join(SHARED, "checkpoints", checkpoint_dir, "val_best.pth")
    return {"name": name, "model": model, "class_features": model == "multiclass-sgcn",
            "mask": "adaptive" if model == "multiclass-sgcn" else "fixed", "checkpoint": checkpoint,
            "data": os.path.join(SHARED, "data", data), "divisor": divisor, "crowd": crowd, "spec": spec,
            "weights": {"path": f"../shared/checkpoints/{checkpoint_dir}/val_best.pth",
                        "sha256": sha256_file(checkpoint),
                        "safetensors_path": f"../shared/checkpoints/{checkpoint_dir}/val_best.safetensors",
                        "safetensors_sha256": sha256_file(checkpoint.replace(".pth", ".safetensors"))},
            "units": units}


def golden_sets() -> List[dict]:
    """The official checkpoints (Multiclass-SGCN SDD, the SGCN authors' ETH split), then the models
    of OUR_GOLDEN_MODELS present in weights/. Each set names the spec its weights belong to."""
    sets = [official_set(SET_NAME, "multiclass-sgcn-sdd", "multiclass-sgcn", "sdd", 10.0, True,
                         "codegen/specs/mcsgcn_sdd_official.json",
                         "SDD model units: pixels / 10 (published protocol); errors x 10 give pixels"),
            # One split pins the released SGCN's name map; its code path is sgcn_eth-ours' (no crowd).
            official_set("sgcn-eth-official", "sgcn-eth", "sgcn", "eth-ucy/eth", 1.0, False,
                         "codegen/specs/sgcn_eth_official.json", "meters")]
    weights_dir = os.path.join(PROJECT, "weights")
    first_of_kind = set()
    for name in OUR_GOLDEN_MODELS:
        spec_path = os.path.join(weights_dir, f"{name}.json")
        if not os.path.exists(spec_path):
            continue
        with open(spec_path) as f:
            spec = json.load(f)
        sdd = spec["coordinate_divisor"] != 1.0
        sets.append({"name": f"{name}-ours", "model": spec["model"], "class_features": spec["config"]["class_features"],
                     "mask": spec["config"]["mask"], "safetensors": os.path.join(weights_dir, spec["weights"]),
                     "data": os.path.join(SHARED, spec["dataset"]), "divisor": spec["coordinate_divisor"],
                     "crowd": spec["model"] not in first_of_kind,
                     "weights": {"path": f"weights/{spec['weights']}", "sha256": spec["sha256"]},
                     "spec": f"weights/{name}.json",
                     "units": "pixels / 10" if sdd else "meters"})
        first_of_kind.add(spec["model"])
    return sets


def load_set_model(gset: dict):
    model = SGCN(class_features=gset["class_features"], mask=gset["mask"]).eval()
    if "checkpoint" in gset:
        return model, load_official(model, torch.load(gset["checkpoint"], map_location="cpu"))
    tensors, _ = safetensors_io.load(gset["safetensors"])
    model.load_state_dict({k: torch.from_numpy(v.copy()) for k, v in tensors.items()})
    return model, []


def build(out_dir: str, check: bool) -> int:
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    index = {"generator": "training/trajmicro_train/goldens.py", "torch": torch.__version__, "numpy": np.__version__,
             "tolerance": TOLERANCE, "sets": []}
    mismatches = 0
    total = 0
    for gset in golden_sets():
        model, unused = load_set_model(gset)
        windows = tdata.load_split(os.path.join(gset["data"], "test"), divisor=gset["divisor"])
        dataset = os.path.relpath(gset["data"], SHARED)
        scenes = []
        for label, index_in_split in pick_real_windows(windows):
            w = windows[index_in_split]
            scenes.append((f"test_{label}_n{w.num_agents}", w,
                           {"dataset": dataset, "split": "test", "window_index": index_in_split, "file": w.file,
                            "start_index": w.start_index, "coordinate_divisor": gset["divisor"]}))
        # The 64-agent crowd only in the official set (it alone is 3.5 MB); sets of ours get 32 agents.
        crowd = "crowd_64" if gset["name"] == SET_NAME else "crowd_32"
        synthetic = ["two_agents", "stationary_agent", "coincident_agents"] + ([crowd] if gset["crowd"] else [])
        for name in synthetic:
            scenes.append((f"synthetic_{name}", synthetic_window(name),
                           {"synthetic": name, "generator": "trajmicro_train.goldens.synthetic_window"}))
        os.makedirs(os.path.join(out_dir, gset["name"]), exist_ok=True)
        entry = {"name": gset["name"], "family": "sgcn", "model": gset["model"], "spec": gset["spec"],
                 **({"cpp_rule_not_asserted": NOT_ASSERTED[gset["name"]]} if gset["name"] in NOT_ASSERTED else {}),
                 "config": {"class_features": gset["class_features"], "mask": gset["mask"]},
                 "weights": {**gset["weights"], "unused_tensors": unused}, "units": gset["units"], "scenes": []}
        for name, window, source in scenes:
            blob = safetensors_io.dumps(scene_tensors(model, window), {"scene": name, "model": gset["model"]})
            rel_path = f"{gset['name']}/{name}.safetensors"
            mismatches += write_or_compare(out_dir, rel_path, blob, check)
            entry["scenes"].append({"name": name, "file": rel_path, "num_agents": window.num_agents, "source": source,
                                    "sha256": hashlib.sha256(blob).hexdigest(), "bytes": len(blob)})
            total += len(blob)
        index["sets"].append(entry)
    if os.path.isfile(UNIEDGE_CHECKPOINT):
        entry, uniedge_mismatches, uniedge_bytes = uniedge_set_entry(out_dir, check)
        index["sets"].append(entry)
        mismatches += uniedge_mismatches
        total += uniedge_bytes
    text = json.dumps(index, indent=2) + "\n"
    index_path = os.path.join(out_dir, "index.json")
    if check:
        same = os.path.exists(index_path) and open(index_path).read() == text
        print(f"{'same' if same else 'DIFFERENT'}  index.json")
        return 1 if mismatches or not same else 0
    with open(index_path, "w") as f:
        f.write(text)
    print(f"wrote {len(index['sets'])} set(s), {sum(len(e['scenes']) for e in index['sets'])} scenes, "
          f"{total / 1e6:.2f} MB, to {out_dir}")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="write or check the golden vectors")
    parser.add_argument("--out", default=OUT)
    parser.add_argument("--check", action="store_true", help="regenerate in memory and compare with the files")
    args = parser.parse_args(argv)
    return build(args.out, args.check)


if __name__ == "__main__":
    sys.exit(main())

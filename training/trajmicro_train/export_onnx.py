"""The PyTorch references exported to ONNX as a user picking ONNX Runtime would (issue 19, item 6):
torch.onnx.export, opset 17, one static-shape file per model and agent count, on the scenes the
PyTorch timing uses (timing.scene, timing.uniedge_scene), with those inputs and PyTorch's output
beside each file so an ONNX Runtime run can be checked against PyTorch before it is timed.

    cd training && /usr/bin/python3 -m trajmicro_train.export_onnx --out ../build/onnx \
        [--models mcsgcn uniedge] [--agents 2 4 ...]

Writes <out>/<model>_<n>.onnx, one raw little-endian float32 file per input
(<model>_<n>.<input>.f32) and PyTorch's output (<model>_<n>.torch.f32), and <out>/manifest.json
(files, input and output names and shapes, weights). Weights: the official checkpoints (Multiclass-SGCN
SDD, UniEdge ETH) when present, else the random initialisation (timing does not depend on the
values; the check compares like with like either way).

UniEdge does not export as written: torch 1.13's exporter has no opset-17 rule for
aten::scatter_reduce (the graph attention's per-destination maximum), and it writes the
whole-graph LayerNorm, which has no affine, as a LayerNormalization without its scale input, which
the ONNX checker rejects; and its index_add_ export silently drops repeated destinations (it warns
so), which every node with two neighbours has. The exported UniEdge therefore computes those steps
as a user porting it would (uniedge_exportable): the maximum over a dense destination-by-edge
mask, the LayerNorm written out, the sums by scatter_add. Both are the same functions rounded differently; the PyTorch output stored beside the
file is the unmodified reference's, so the ONNX Runtime check covers them.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import types

import numpy as np
import torch
import torch.nn.functional as F

from . import safetensors_io, timing, uniedge
from .model import SGCN, load_official

MODELS = ("mcsgcn", "uniedge")


def mcsgcn_model() -> tuple[SGCN, str]:
    model = SGCN(True, "adaptive").eval()
    if os.path.isfile(timing.OFFICIAL):
        load_official(model, torch.load(timing.OFFICIAL, map_location="cpu"))
        return model, "official multiclass-sgcn-sdd"
    return model, "random init"


def uniedge_model() -> tuple[uniedge.UniEdge, str]:
    model = uniedge.UniEdge().eval()
    if os.path.isfile(timing.UNIEDGE):
        tensors, _ = safetensors_io.load(timing.UNIEDGE)
        uniedge.load_official(model, {k: torch.from_numpy(v.copy()) for k, v in tensors.items()})
        return model, "official uniedge-eth"
    return model, "random init"


def _sum_into(like: torch.Tensor, dst: torch.Tensor, rows: torch.Tensor) -> torch.Tensor:
    """zeros_like(like) with rows[e] added into row dst[e]: scatter_add (ScatterElements with
    reduction add), not index_add_, whose export drops repeated destinations."""
    index = dst[:, None] + torch.zeros_like(rows, dtype=torch.long)  # rows' shape, as the exporter asks
    return torch.zeros_like(like).scatter_add(0, index, rows)


def _gat_dense_max(self: uniedge.GATv2, x: torch.Tensor, edges: torch.Tensor) -> torch.Tensor:
    """GATv2.forward with each destination's maximum score taken over a dense (nodes, edges) mask
    (Equal, Where, ReduceMax in ONNX) instead of scatter_reduce, its sums by scatter_add."""
    src, dst = edges[0], edges[1]
    xl, xr = self.lin_l(x), self.lin_r(x)
    scores = (F.leaky_relu(xl[src] + xr[dst], uniedge.GAT_SLOPE) * self.att.view(-1)).sum(-1)
    m = x.shape[0]
    into = dst[None, :] == torch.arange(m)[:, None]
    top = torch.where(into, scores[None, :], torch.full_like(scores, -math.inf)[None, :]).amax(dim=1)
    weights = torch.exp(scores - top[dst])
    total = torch.zeros(m, dtype=x.dtype).scatter_add(0, dst, weights)
    alpha = weights / (total[dst] + 1e-16)
    return _sum_into(xl, dst, alpha[:, None] * xl[src]) + self.bias


def _node_gcn_explicit_norm(self: uniedge.NodeGCN, h: torch.Tensor, edges: torch.Tensor,
                            edge_out: torch.Tensor) -> torch.Tensor:
    """NodeGCN.forward with the whole-graph LayerNorm as its mean, variance and division, its sum by
    scatter_add."""
    y = self.lin(h)
    src = torch.cat([edges[0], edges[1]])
    dst = torch.cat([edges[1], edges[0]])
    agg = F.relu(_sum_into(y, dst, edge_out.reshape(-1)[:, None] * y[src]))
    z = self.bias + y + agg
    centred = z - z.mean()
    return centred / torch.sqrt((centred * centred).mean() + uniedge.LN_EPS)


def uniedge_exportable(model: uniedge.UniEdge) -> uniedge.UniEdge:
    """The same model instance with the two steps the exporter cannot take rewritten (module docs)."""
    model.NodeGAT.forward = types.MethodType(_gat_dense_max, model.NodeGAT)
    model.NodeGCN.forward = types.MethodType(_node_gcn_explicit_norm, model.NodeGCN)
    return model


def _model_inputs(name: str, n: int) -> tuple[tuple[str, ...], tuple[torch.Tensor, ...], str]:
    if name == "mcsgcn":
        return ("v",), (timing.scene(n),), "gaussian"
    positions, goal, placeholder = timing.uniedge_scene(n)
    return ("positions", "goal", "placeholder"), (positions, goal, placeholder), "head"


def export(out_dir: str, agent_counts, models=MODELS) -> dict:
    os.makedirs(out_dir, exist_ok=True)
    entries, weights = [], {}
    for name in models:
        # PyTorch's output comes from the unmodified model, the ONNX file from a second instance
        # (UniEdge's rewritten, uniedge_exportable).
        if name == "mcsgcn":
            model, weights[name] = mcsgcn_model()
            exported = model
        else:
            model, weights[name] = uniedge_model()
            exported = uniedge_exportable(uniedge_model()[0])
        for n in agent_counts:
            input_names, inputs, output_name = _model_inputs(name, n)
            with torch.no_grad():
                reference = model(*inputs)
            stem = f"{name}_{n}"
            torch.onnx.export(exported, inputs, os.path.join(out_dir, stem + ".onnx"), opset_version=17,
                              input_names=list(input_names), output_names=[output_name])
            files = []
            for input_name, tensor in zip(input_names, inputs):
                file = f"{stem}.{input_name}.f32"
                tensor.numpy().astype("<f4").tofile(os.path.join(out_dir, file))
                files.append({"name": input_name, "file": file, "shape": list(tensor.shape)})
            reference.numpy().astype("<f4").tofile(os.path.join(out_dir, stem + ".torch.f32"))
            entries.append({"model": name, "agents": n, "onnx": stem + ".onnx", "inputs": files,
                            "torch_output": stem + ".torch.f32", "output_name": output_name,
                            "output_shape": list(reference.shape)})
    manifest = {"torch": torch.__version__, "opset": 17, "weights": weights, "entries": entries}
    with open(os.path.join(out_dir, "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=2)
    return manifest


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="export the PyTorch references to ONNX, one file per model and n")
    parser.add_argument("--out", required=True, help="directory for the .onnx files, inputs, outputs, manifest")
    parser.add_argument("--models", nargs="+", choices=MODELS, default=list(MODELS))
    parser.add_argument("--agents", type=int, nargs="+", default=list(timing.AGENT_COUNTS))
    args = parser.parse_args(argv)
    manifest = export(args.out, args.agents, args.models)
    print(f"exported {len(manifest['entries'])} files to {args.out} ({manifest['weights']}, opset 17)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

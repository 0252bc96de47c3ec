"""UniEdge in PyTorch: the released ETH checkpoint's forward pass, as docs/models.md specifies it.

One scene at a time. Inputs: the observed absolute positions P (N, 8, 2) in metres, the goal
displacement g (N, 2) that goal retrieval chose per agent, and the placeholder (N, 128) that the
released code draws afresh at every forward (we take it as an input, so the C++ side and the
goldens can give the very same draw). Output: (12, N, 5) = (mean_dx, mean_dy, log_sx, log_sy,
rho_raw) per future step and agent, the SGCN family's head layout.

The steps, each with the quirk (⚑) the checkpoint was trained with:
  1. u = v - g for every observed displacement v (v[0] = 0, so u[0] = -g); g is not added back.
  2. node features [Lin(1->32)(|u|) | Lin(1->32)(angle) | Lin(2->64)(u)], angle between u and the
     previous u (the first step's previous is itself).
  3. six patches of three steps; inside a patch node i*3+s (agent-major).
  4. edges src->dst (src != dst) where sqrt(dx^2 + dy^2) + 1e-6 < 2 over the patch's absolute
     positions, row-major in (src, dst); attribute d (with the epsilon).
  5. GATv2 (one head, no self loops, LeakyReLU 0.2); a node without incoming edges gets the bias.
  6. edge branch Lin(1->128) -> Lin_nobias(128->128) + bias -> Lin(128->2): affine in d.
  7. fusion GCN ⚑: the edge list doubled [E ; E reversed], the (E, 2) edge outputs flattened
     row-major so doubled edge r gets w[r // 2][r % 2]; ReLU of the weighted sum at each node;
     bias + y + agg; LayerNorm over the whole graph ⚑ (one mean and variance over 3N x 128, no
     affine); + the patch's input features; mean over the patch's 3 steps -> one token.
  8. tokens [6 patch tokens ; 12 x placeholder ⚑] + W_pos.
  9. 2 post-norm transformer layers per agent over its 18 tokens (4 heads x 32, GELU with erf),
     a final LayerNorm, Lin(128->5) on every token, the last 12 kept.
"""
from __future__ import annotations

import math
import warnings
from typing import Dict, List, Optional, Tuple

import torch
from torch import nn
from torch.nn import functional as F

WIDTH = 128
HEADS = 4
FFN_WIDTH = 256
LAYERS = 2
OBS_LEN = 8
PRED_LEN = 12
PATCH_LEN = 3
PATCH_STRIDE = 1
NUM_PATCHES = (OBS_LEN - PATCH_LEN) // PATCH_STRIDE + 1  # 6
DIST_THRESHOLD = 2.0
DIST_EPS = 1e-6
ANGLE_EPS = 1e-6
GAT_SLOPE = 0.2
LN_EPS = 1e-5

# Stored tensors of the released checkpoint that the forward never reads (docs/models.md).
UNUSED_PREFIXES = ("embedding.", "cls_head.", "nei_embedding.", "reg_head.", "embedding_traj.", "traj_embedding.",
                   "traj_transform.", "ln.", "graph_construction.", "BN.", "MPNN.", "NodeGCN.layer_norm.",
                   "single_step_placeholder", "step_placeholder")


def patch_edges(positions: torch.Tensor) -> Tuple[torch.Tensor, torch.Tensor]:
    """Edges of one patch from its nodes' absolute positions (M, 2): (2, E) index [src; dst] in
    row-major (src, dst) order, and the attribute d = sqrt(dx^2 + dy^2) + 1e-6 (float32, computed
    explicitly: cdist's other formula could move a borderline edge)."""
    diff = positions[:, None, :] - positions[None, :, :]
    d = torch.sqrt(diff[..., 0] * diff[..., 0] + diff[..., 1] * diff[..., 1]) + DIST_EPS
    m = positions.shape[0]
    index = torch.arange(m)
    keep = (d < DIST_THRESHOLD) & (index[:, None] != index[None, :])  # no self edge (ONNX Runtime has no bool EyeLike)
    src, dst = torch.nonzero(keep, as_tuple=True)  # row-major: by src, then dst
    attr = d[src, dst]
    attr = torch.where(torch.isfinite(attr), attr, torch.zeros_like(attr))
    return torch.stack([src, dst]), attr


def norm2(v: torch.Tensor) -> torch.Tensor:
    """|v| over the last axis (of size 2) as sqrt(x * x + y * y), each operation rounded: the
    released torch.linalg.norm, computed explicitly. PyTorch's CPU kernel fuses the second
    multiply-add (one rounding fewer), and the step angle near 0 is so ill-conditioned that this
    one rounding moved the head of a 64-agent scene by 9x the golden tolerance; the C++ side
    computes the same explicit form, as it does the edge lengths."""
    return torch.sqrt(v[..., 0] * v[..., 0] + v[..., 1] * v[..., 1])


def step_angles(u: torch.Tensor) -> torch.Tensor:
    """(N, T, 2) -> (N, T): the angle between u[t] and u[t-1], the first step's previous being u[0]
    itself; cos = (u_prev . u) / ((|u_prev| + 1e-6)(|u| + 1e-6)), clamped to [-1, 1]."""
    u_prev = torch.cat([u[:, :1], u[:, :-1]], dim=1)
    cos = (u_prev * u).sum(-1) / ((norm2(u_prev) + ANGLE_EPS) * (norm2(u) + ANGLE_EPS))
    return torch.acos(torch.clamp(cos, -1.0, 1.0))


class GATv2(nn.Module):
    """GATv2 with one head, no self loops: for edge j->i, e = att . LeakyReLU(lin_l x_j + lin_r x_i),
    softmax over i's incoming edges (max subtracted, denominator + 1e-16), h_i = sum alpha lin_l x_j
    + bias."""

    def __init__(self, width: int = WIDTH):
        super().__init__()
        self.lin_l = nn.Linear(width, width)
        self.lin_r = nn.Linear(width, width)
        self.att = nn.Parameter(torch.zeros(1, 1, width))
        self.bias = nn.Parameter(torch.zeros(width))

    def forward(self, x: torch.Tensor, edges: torch.Tensor) -> torch.Tensor:
        src, dst = edges[0], edges[1]
        xl, xr = self.lin_l(x), self.lin_r(x)
        scores = (F.leaky_relu(xl[src] + xr[dst], GAT_SLOPE) * self.att.view(-1)).sum(-1)
        m = x.shape[0]
        top = torch.full((m,), -math.inf, dtype=x.dtype)
        with warnings.catch_warnings():  # scatter_reduce is "beta" in torch 1.13; its amax is what we need
            warnings.simplefilter("ignore", UserWarning)
            top = top.scatter_reduce(0, dst, scores, "amax", include_self=True)
        weights = torch.exp(scores - top[dst])
        total = torch.zeros(m, dtype=x.dtype).index_add_(0, dst, weights)
        alpha = weights / (total[dst] + 1e-16)
        out = torch.zeros_like(xl).index_add_(0, dst, alpha[:, None] * xl[src])
        return out + self.bias


class EncoderLayer(nn.Module):
    """Post-norm transformer layer: x = LN1(x + MHA(x)); x = LN2(x + FFN(x)). The FFN's two 1x1
    convolutions are stored as Conv1d weights (out, in, 1)."""

    def __init__(self):
        super().__init__()
        self.attention = nn.Module()
        for name in ("query_projection", "key_projection", "value_projection", "out_projection"):
            setattr(self.attention, name, nn.Linear(WIDTH, WIDTH))
        self.conv1 = nn.Conv1d(WIDTH, FFN_WIDTH, 1)
        self.conv2 = nn.Conv1d(FFN_WIDTH, WIDTH, 1)
        self.norm1 = nn.LayerNorm(WIDTH)
        self.norm2 = nn.LayerNorm(WIDTH)

    def forward(self, x: torch.Tensor) -> torch.Tensor:  # (N, L, 128): each agent alone
        a = self.attention
        n, length, _ = x.shape
        head = WIDTH // HEADS
        q = a.query_projection(x).view(n, length, HEADS, head).transpose(1, 2)
        k = a.key_projection(x).view(n, length, HEADS, head).transpose(1, 2)
        v = a.value_projection(x).view(n, length, HEADS, head).transpose(1, 2)
        scores = torch.softmax(q @ k.transpose(-1, -2) * (1.0 / math.sqrt(head)), dim=-1)
        mixed = (scores @ v).transpose(1, 2).reshape(n, length, WIDTH)
        x = self.norm1(x + a.out_projection(mixed))
        y = F.linear(F.gelu(F.linear(x, self.conv1.weight.squeeze(-1), self.conv1.bias)),
                     self.conv2.weight.squeeze(-1), self.conv2.bias)
        return self.norm2(x + y)


class Encoder(nn.Module):
    def __init__(self):
        super().__init__()
        self.attn_layers = nn.ModuleList([EncoderLayer() for _ in range(LAYERS)])
        self.norm = nn.LayerNorm(WIDTH)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        for layer in self.attn_layers:
            x = layer(x)
        return self.norm(x)


def laguerre_basis(x: torch.Tensor, edge_graph, terms: int) -> List[torch.Tensor]:
    """[T_0, ..., T_{terms-1}], the Laguerre basis of the edge features x (E, C) under the edge graph's
    propagation P(v)[d] = sum of weight * v[src] over the graph's (dst, src, weight) entries (thesis
    Alg. 1, in the released HodgeLaguerreConv's order): T_0 = x, T_1 = x - P(x),
    T_{k+1} = (-P(T_k) + (2k + 1) T_k - k T_{k-1}) / (k + 1). The C++ kernel is
    kernels::ref::hodge_laguerre (tests/golden/hodge-laguerre, written by hodge_goldens.py)."""
    dst, src, weight = edge_graph

    def propagate(v: torch.Tensor) -> torch.Tensor:
        return torch.zeros_like(v).index_add_(0, dst, weight[:, None] * v[src])

    basis = [x]
    if terms > 1:
        basis.append(x - propagate(x))
    for k in range(1, terms - 1):
        previous, current = basis[-2], basis[-1]
        basis.append((-propagate(current) + (2 * k + 1) * current - k * previous) / (k + 1))
    return basis


class HodgeGCN(nn.Module):
    """The edge graph convolution: sum over k < K of Lin_nobias_k(T_k) + bias, T_k the Laguerre basis
    (laguerre_basis). The released checkpoint has K = 1: Lin_nobias + bias, the edge-of-edges graph
    unused (and the branch folds); K >= 2 is for models we train ourselves."""

    def __init__(self, k: int = 1):
        super().__init__()
        self.lins = nn.ModuleList([nn.Linear(WIDTH, WIDTH, bias=False) for _ in range(k)])
        self.bias = nn.Parameter(torch.zeros(WIDTH))

    def forward(self, e: torch.Tensor, edge_graph=None) -> torch.Tensor:
        if len(self.lins) == 1:
            return self.lins[0](e) + self.bias
        out = None
        for lin, t in zip(self.lins, laguerre_basis(e, edge_graph, len(self.lins))):
            out = lin(t) if out is None else out + lin(t)
        return out + self.bias


class NodeGCN(nn.Module):
    """The fusion GCN: y = Lin_nobias(h); doubled edges weighted as released; whole-graph LN."""

    def __init__(self):
        super().__init__()
        self.lin = nn.Linear(WIDTH, WIDTH, bias=False)
        self.bias = nn.Parameter(torch.zeros(WIDTH))

    def forward(self, h: torch.Tensor, edges: torch.Tensor, edge_out: torch.Tensor) -> torch.Tensor:
        y = self.lin(h)
        src = torch.cat([edges[0], edges[1]])  # [E ; E reversed]
        dst = torch.cat([edges[1], edges[0]])
        weights = edge_out.reshape(-1)  # doubled edge r gets w[r // 2][r % 2] (⚑)
        agg = F.relu(torch.zeros_like(y).index_add_(0, dst, weights[:, None] * y[src]))
        z = self.bias + y + agg
        return F.layer_norm(z, z.shape, eps=LN_EPS)  # one mean and variance over the graph (⚑)


class UniEdge(nn.Module):
    def __init__(self):
        super().__init__()
        self.embedding_norm = nn.Linear(1, 32)
        self.embedding_angle = nn.Linear(1, 32)
        self.embedding_vel = nn.Linear(2, 64)
        self.EdgeEmbed = nn.Linear(1, WIDTH)
        self.HodgeGCN = HodgeGCN()
        self.EdgeCausal = nn.Linear(WIDTH, 2)
        self.NodeGAT = GATv2()
        self.NodeGCN = NodeGCN()
        self.W_pos = nn.Parameter(torch.zeros(NUM_PATCHES + PRED_LEN, WIDTH))
        self.encoder = Encoder()
        self.output = nn.Linear(WIDTH, 5)

    def node_features(self, u: torch.Tensor) -> torch.Tensor:
        """(N, 8, 2) goal-relative displacements -> (N, 8, 128)."""
        speed = norm2(u)
        return torch.cat([self.embedding_norm(speed[..., None]), self.embedding_angle(step_angles(u)[..., None]),
                          self.embedding_vel(u)], dim=-1)

    def folded_edge_branch(self) -> Tuple[torch.Tensor, torch.Tensor]:
        """The edge branch Lin(1->128) -> Lin_nobias(128->128) + bias -> Lin(128->2) is affine in
        the scalar d: (slope (2,), intercept (2,)) with out = d * slope + intercept. The same
        function as the three layers (rounded differently), 128x cheaper per edge, and it trains
        the same parameters."""
        embed, hodge, causal = self.EdgeEmbed, self.HodgeGCN, self.EdgeCausal
        slope = causal.weight @ (hodge.lins[0].weight @ embed.weight[:, 0])
        intercept = causal.weight @ (hodge.lins[0].weight @ embed.bias + hodge.bias) + causal.bias
        return slope, intercept

    def forward_batch(self, batch: "SceneBatch", goal: torch.Tensor, placeholder: torch.Tensor) -> torch.Tensor:
        """Many scenes at once for training: the same function as forward() scene by scene (the
        graphs are disjoint; the doubled-edge weights and the whole-graph LayerNorm stay per
        scene; the edge branch folded), with the edges computed once per window. goal (A, 2) and
        placeholder (A, 128) for the batch's A agents, scene by scene. Returns (A, 12, 5)."""
        a = batch.positions.shape[0]
        v = torch.zeros_like(batch.positions)
        v[:, 1:] = batch.positions[:, 1:] - batch.positions[:, :-1]
        x = self.node_features(v - goal[:, None, :])
        slope, intercept = self.folded_edge_branch()
        tokens = []
        for p, graph in enumerate(batch.patches):
            steps = slice(p * PATCH_STRIDE, p * PATCH_STRIDE + PATCH_LEN)
            xp = x[:, steps].reshape(a * PATCH_LEN, WIDTH)
            h = _gat_sparse(self.NodeGAT, xp, graph.edges)
            edge_out = graph.attr[:, None] * slope + intercept
            y = self.NodeGCN.lin(h)
            weights = edge_out.reshape(-1)[graph.doubled_weight]
            agg = F.relu(_sparse_aggregate(graph.doubled_dst, graph.doubled_src, weights, y))
            z = self.NodeGCN.bias + y + agg
            tokens.append((_scene_layer_norm(z, batch.node_scene, batch.node_count) + xp)
                          .view(a, PATCH_LEN, WIDTH).mean(dim=1))
        sequence = torch.cat([torch.stack(tokens, dim=1), placeholder[:, None, :].expand(a, PRED_LEN, WIDTH)], dim=1)
        return self.output(self.encoder(sequence + self.W_pos))[:, NUM_PATCHES:]

    def forward(self, positions: torch.Tensor, goal: torch.Tensor, placeholder: torch.Tensor,
                intermediates: Optional[Dict[str, object]] = None) -> torch.Tensor:
        n = positions.shape[0]
        v = torch.zeros_like(positions)
        v[:, 1:] = positions[:, 1:] - positions[:, :-1]
        u = v - goal[:, None, :]
        x = self.node_features(u)
        tokens = []
        patches: List[Dict[str, torch.Tensor]] = []
        for p in range(NUM_PATCHES):
            steps = slice(p * PATCH_STRIDE, p * PATCH_STRIDE + PATCH_LEN)
            xp = x[:, steps].reshape(n * PATCH_LEN, WIDTH)  # node i*3+s
            edges, d = patch_edges(positions[:, steps].reshape(n * PATCH_LEN, 2))
            h = self.NodeGAT(xp, edges)
            edge_out = self.EdgeCausal(self.HodgeGCN(self.EdgeEmbed(d[:, None])))
            fused = self.NodeGCN(h, edges, edge_out) + xp
            tokens.append(fused.view(n, PATCH_LEN, WIDTH).mean(dim=1))
            if intermediates is not None:
                patches.append({"edges": edges, "edge_attr": d, "gat": h, "edge_out": edge_out, "fused": fused})
        sequence = torch.cat([torch.stack(tokens, dim=1), placeholder[:, None, :].expand(n, PRED_LEN, WIDTH)], dim=1)
        sequence = sequence + self.W_pos
        encoded = self.encoder(sequence)
        head = self.output(encoded)[:, NUM_PATCHES:]  # (N, 12, 5)
        if intermediates is not None:
            intermediates.update({"u": u, "node_features": x, "patches": patches, "tokens": sequence,
                                  "encoded": encoded})
        return head.permute(1, 0, 2).contiguous()


class _EdgeAggregate(torch.autograd.Function):
    """out[dst] += weight * y[src] over the edges as a sparse (M, M) x (M, C) product (repeated
    pairs add up): much faster to train than gathering E x C rows. The weights' gradient is
    formed edge by edge (torch's own sparse backward forms a dense M x M product)."""

    @staticmethod
    def forward(ctx, dst, src, weight, y):
        m = y.shape[0]
        ctx.save_for_backward(dst, src, weight, y)
        return torch.sparse.mm(torch.sparse_coo_tensor(torch.stack([dst, src]), weight, (m, m)), y)

    @staticmethod
    def backward(ctx, grad):
        dst, src, weight, y = ctx.saved_tensors
        m = y.shape[0]
        grad_y = torch.sparse.mm(torch.sparse_coo_tensor(torch.stack([src, dst]), weight, (m, m)), grad)
        grad_weight = (grad[dst] * y[src]).sum(dim=1)
        return None, None, grad_weight, grad_y


def _sparse_aggregate(dst: torch.Tensor, src: torch.Tensor, weight: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
    return _EdgeAggregate.apply(dst, src, weight, y)


def _gat_sparse(gat: GATv2, x: torch.Tensor, edges: torch.Tensor) -> torch.Tensor:
    """GATv2.forward with the weighted sum as a sparse product (the training path). The per-node
    maximum is a constant shift of each softmax, so it carries no gradient and is detached."""
    src, dst = edges[0], edges[1]
    xl, xr = gat.lin_l(x), gat.lin_r(x)
    scores = F.leaky_relu(xl[src] + xr[dst], GAT_SLOPE) @ gat.att.view(-1)
    m = x.shape[0]
    with torch.no_grad(), warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        top = torch.full((m,), -math.inf, dtype=x.dtype).scatter_reduce(0, dst, scores, "amax", include_self=True)
    weights = torch.exp(scores - top[dst])
    total = torch.zeros(m, dtype=x.dtype).index_add_(0, dst, weights)
    return _sparse_aggregate(dst, src, weights / (total[dst] + 1e-16), xl) + gat.bias


def _scene_layer_norm(z: torch.Tensor, node_scene: torch.Tensor, node_count: torch.Tensor) -> torch.Tensor:
    """LayerNorm over each scene's whole graph (its nodes x 128 values), no affine."""
    count = (node_count * z.shape[1]).to(z.dtype)
    mean = torch.zeros(count.shape[0], dtype=z.dtype).index_add_(0, node_scene, z.sum(dim=1)) / count
    centred = z - mean[node_scene, None]
    var = torch.zeros(count.shape[0], dtype=z.dtype).index_add_(0, node_scene, (centred * centred).sum(dim=1)) / count
    return centred * torch.rsqrt(var + LN_EPS)[node_scene, None]


class PatchGraph:
    """One patch's edges over a batch of scenes, global node indices, with the fusion GCN's doubled
    list: per scene [its E edges ; reversed], doubled edge r of the scene taking the scene's flat
    weight r (⚑), i.e. flat index 2 * (scene's first edge) + r of the batch's (E_total, 2) outputs."""

    def __init__(self, edges: torch.Tensor, attr: torch.Tensor, doubled_src: torch.Tensor,
                 doubled_dst: torch.Tensor, doubled_weight: torch.Tensor):
        self.edges, self.attr = edges, attr
        self.doubled_src, self.doubled_dst, self.doubled_weight = doubled_src, doubled_dst, doubled_weight


class SceneBatch:
    """Scenes concatenated agent by agent. scene_edges[k][p] = patch_edges() of scene k's patch p
    (local node indices), computed once per window by the caller."""

    def __init__(self, positions: List[torch.Tensor], scene_edges: List[List[Tuple[torch.Tensor, torch.Tensor]]]):
        sizes = [p.shape[0] for p in positions]
        self.positions = torch.cat(positions)
        scene = torch.repeat_interleave(torch.arange(len(sizes)), torch.tensor(sizes))
        self.agent_scene = scene
        self.node_scene = torch.repeat_interleave(scene, PATCH_LEN)
        self.node_count = torch.tensor(sizes) * PATCH_LEN
        node_offsets = [0]
        for n in sizes[:-1]:
            node_offsets.append(node_offsets[-1] + n * PATCH_LEN)
        self.patches: List[PatchGraph] = []
        for p in range(NUM_PATCHES):
            edges, attrs, dsrc, ddst, dweight = [], [], [], [], []
            edge_offset = 0
            for k, offset in enumerate(node_offsets):
                local, attr = scene_edges[k][p]
                e = local.shape[1]
                g = local + offset
                edges.append(g)
                attrs.append(attr)
                dsrc.append(torch.cat([g[0], g[1]]))
                ddst.append(torch.cat([g[1], g[0]]))
                dweight.append(2 * edge_offset + torch.arange(2 * e))
                edge_offset += e
            self.patches.append(PatchGraph(torch.cat(edges, dim=1), torch.cat(attrs), torch.cat(dsrc), torch.cat(ddst),
                                           torch.cat(dweight)))


def scene_patch_edges(positions: torch.Tensor) -> List[Tuple[torch.Tensor, torch.Tensor]]:
    """patch_edges() of each of the six patches of one scene's (N, 8, 2) observed positions."""
    n = positions.shape[0]
    return [patch_edges(positions[:, p * PATCH_STRIDE:p * PATCH_STRIDE + PATCH_LEN].reshape(n * PATCH_LEN, 2))
            for p in range(NUM_PATCHES)]


def load_official(model: UniEdge, state: Dict[str, torch.Tensor]) -> List[str]:
    """Loads the released checkpoint (its names are ours). Returns the stored tensors the forward
    never reads; every other stored tensor must fill a parameter, and every parameter be filled."""
    used = {k: v for k, v in state.items() if not k.startswith(UNUSED_PREFIXES)}
    missing, unexpected = model.load_state_dict(used, strict=False)
    if missing or unexpected:
        raise KeyError(f"checkpoint does not fit UniEdge: missing {missing}, unexpected {unexpected}")
    return sorted(k for k in state if k.startswith(UNUSED_PREFIXES))

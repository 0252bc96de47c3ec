"""SGCN and Multiclass-SGCN in PyTorch, exactly as docs/models.md specifies.

One module, two switches: `class_features` (Multiclass-SGCN: the one-hot agent class joins the
attention embeddings and the graph-convolution input) and `mask` ("fixed": keep sigmoid values
above 0.5; "adaptive": keep values above the mean over the 4 heads at the same position). The
forward takes one scene and can return every named intermediate, for the goldens.

Input V: (T, N, 3 + C) float32 with features (t + 1, dx, dy, class one-hot...), C = 6 or 0.
Output: (P, N, 5) = (mean_dx, mean_dy, log_sx, log_sy, rho_raw) per future step and agent.
"""
from __future__ import annotations

from typing import Dict, Optional, Tuple

import torch
from torch import nn

HEADS = 4
MODEL_WIDTH = 64
GCN_WIDTH = MODEL_WIDTH // HEADS  # 16
NUM_MASK_LAYERS = 7
NUM_CLASSES = 6
# Model kinds of the training and export commands: (class_features, mask).
MODELS = {"sgcn": (False, "fixed"), "mcsgcn": (True, "adaptive")}


class AttentionScores(nn.Module):
    """Multi-head dot-product attention scores over one axis (agents or steps).

    e = motion_embed(motion) [+ class_embed(classes)], Q = query(e), K = key(e), 4 heads of 16;
    scores = softmax(Q_h K_h^T / sqrt(64)) - scaled by the model width, not the head width, as the
    released code does.
    """

    def __init__(self, motion_dims: int, class_dims: int):
        super().__init__()
        self.motion_dims = motion_dims
        self.motion_embed = nn.Linear(motion_dims, MODEL_WIDTH)
        self.class_embed = nn.Linear(class_dims, MODEL_WIDTH) if class_dims > 0 else None
        self.query = nn.Linear(MODEL_WIDTH, MODEL_WIDTH)
        self.key = nn.Linear(MODEL_WIDTH, MODEL_WIDTH)
        self.scale = float(MODEL_WIDTH) ** 0.5

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        # x: (B, L, motion_dims + class_dims) -> (B, heads, L, L)
        e = self.motion_embed(x[..., :self.motion_dims])
        if self.class_embed is not None:
            e = e + self.class_embed(x[..., self.motion_dims:])
        b, l, _ = e.shape
        q = self.query(e).reshape(b, l, HEADS, GCN_WIDTH).permute(0, 2, 1, 3)
        k = self.key(e).reshape(b, l, HEADS, GCN_WIDTH).permute(0, 2, 1, 3)
        return torch.softmax(torch.matmul(q, k.transpose(-1, -2)) / self.scale, dim=-1)


class AsymmetricConv(nn.Module):
    """y = PReLU(conv3x1(x) + conv1x3(x)) + x on (B, 4, H, W); conv3x1 has no bias."""

    def __init__(self, channels: int = HEADS):
        super().__init__()
        self.conv3x1 = nn.Conv2d(channels, channels, kernel_size=(3, 1), padding=(1, 0), bias=False)
        self.conv1x3 = nn.Conv2d(channels, channels, kernel_size=(1, 3), padding=(0, 1))
        self.prelu = nn.PReLU()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.prelu(self.conv1x3(x) + self.conv3x1(x)) + x


class GraphConv(nn.Module):
    """PReLU(Linear_nobias(Z @ X))."""

    def __init__(self, in_dims: int, out_dims: int = GCN_WIDTH):
        super().__init__()
        self.linear = nn.Linear(in_dims, out_dims, bias=False)
        self.prelu = nn.PReLU()

    def forward(self, x: torch.Tensor, adjacency: torch.Tensor) -> torch.Tensor:
        return self.prelu(self.linear(torch.matmul(adjacency, x)))


class TcnBlock(nn.Module):
    def __init__(self, in_channels: int, out_channels: int):
        super().__init__()
        self.conv = nn.Conv2d(in_channels, out_channels, 3, padding=1)
        self.prelu = nn.PReLU()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.prelu(self.conv(x))


def zero_softmax(x: torch.Tensor, dim: int = -1, eps: float = 1e-5) -> torch.Tensor:
    """(exp(x) - 1)^2 / (sum (exp(x) - 1)^2 + eps): exact zeros stay zero."""
    y = torch.pow(torch.exp(x) - 1.0, 2)
    return y / (torch.sum(y, dim=dim, keepdim=True) + eps)


class SGCN(nn.Module):
    def __init__(self, class_features: bool, mask: str, obs_len: int = 8, pred_len: int = 12):
        super().__init__()
        if mask not in ("fixed", "adaptive"):
            raise ValueError(f"mask must be 'fixed' or 'adaptive', not {mask!r}")
        self.class_features = class_features
        self.mask = mask
        self.obs_len = obs_len
        self.pred_len = pred_len
        c = NUM_CLASSES if class_features else 0
        self.num_features = 3 + c
        self.spatial_attn = AttentionScores(2, c)
        self.temporal_attn = AttentionScores(3, c)
        self.fusion_conv = nn.Conv2d(obs_len, obs_len, 1)
        self.fusion_prelu = nn.PReLU()
        self.spatial_mask_layers = nn.ModuleList(AsymmetricConv() for _ in range(NUM_MASK_LAYERS))
        self.temporal_mask_layers = nn.ModuleList(AsymmetricConv() for _ in range(NUM_MASK_LAYERS))
        self.gcn_st_spatial = GraphConv(2 + c)
        self.gcn_st_temporal = GraphConv(GCN_WIDTH)
        self.gcn_ts_temporal = GraphConv(2 + c)
        self.gcn_ts_spatial = GraphConv(GCN_WIDTH)
        self.head_mix = nn.Conv2d(HEADS, HEADS, kernel_size=1, bias=False)
        self.tcn = nn.ModuleList([TcnBlock(obs_len, pred_len)] + [TcnBlock(pred_len, pred_len) for _ in range(4)])
        self.output = nn.Linear(GCN_WIDTH, 5)

    def _threshold(self, m: torch.Tensor) -> torch.Tensor:
        """m: (B, outer, heads, L, L) sigmoid values -> survivors keep their value, the rest 0."""
        if self.mask == "fixed":
            return torch.where(m > 0.5, m, torch.zeros_like(m))
        return torch.where(m > m.mean(dim=2, keepdim=True), m, torch.zeros_like(m))

    def forward(self, v: torch.Tensor, intermediates: Optional[Dict[str, torch.Tensor]] = None) -> torch.Tensor:
        """v: (T, N, F) for one scene -> (12, N, 5); or (B, T, N, F) for B scenes of equal N ->
        (B, 12, N, 5), computed scene by scene exactly as B = 1 (batching only merges leading dims).
        If `intermediates` is a dict, every named stage is stored in it (without the batch dim for
        a single scene)."""
        if v.dim() == 3:
            single = {} if intermediates is not None else None
            out = self.forward_batch(v.unsqueeze(0), single)
            if intermediates is not None:
                intermediates.update({k: t[0] for k, t in single.items()})
            return out[0]
        return self.forward_batch(v, intermediates)

    def forward_batch(self, v: torch.Tensor, intermediates: Optional[Dict[str, torch.Tensor]] = None) -> torch.Tensor:
        keep = intermediates is not None

        def record(name: str, value: torch.Tensor) -> None:
            if keep:
                intermediates[name] = value.detach().clone()

        b, t_len, n, f = v.shape
        assert t_len == self.obs_len and f == self.num_features, (v.shape, self.num_features)
        spatial_in = v[..., 1:].reshape(b * t_len, n, f - 1)                # per (scene, step) over agents
        temporal_in = v.permute(0, 2, 1, 3).reshape(b * n, t_len, f)        # per (scene, agent) over steps
        a_s = self.spatial_attn(spatial_in).view(b, t_len, HEADS, n, n)     # (B, T, 4, N, N)
        a_t = self.temporal_attn(temporal_in).view(b, n, HEADS, t_len, t_len)  # (B, N, 4, T, T)
        record("attention_spatial", a_s)
        record("attention_temporal", a_t)

        heads_outer = a_s.permute(0, 2, 1, 3, 4).reshape(b * HEADS, t_len, n, n)  # T as channels
        fused = self.fusion_prelu(self.fusion_conv(heads_outer)) + heads_outer
        f_s = fused.view(b, HEADS, t_len, n, n).permute(0, 2, 1, 3, 4)     # (B, T, 4, N, N)
        record("fused_spatial", f_s)

        x_s = f_s.reshape(b * t_len, HEADS, n, n)
        x_t = a_t.reshape(b * n, HEADS, t_len, t_len)
        for spatial_layer, temporal_layer in zip(self.spatial_mask_layers, self.temporal_mask_layers):
            x_s = spatial_layer(x_s)
            x_t = temporal_layer(x_t)
        x_s = x_s.view(b, t_len, HEADS, n, n)
        x_t = x_t.view(b, n, HEADS, t_len, t_len)
        record("mask_logits_spatial", x_s)
        record("mask_logits_temporal", x_t)
        m_s = self._threshold(torch.sigmoid(x_s)) + torch.eye(n, dtype=v.dtype)
        m_t = self._threshold(torch.sigmoid(x_t)) + torch.eye(t_len, dtype=v.dtype)
        record("mask_spatial", m_s)
        record("mask_temporal", m_t)

        z_s = zero_softmax(a_s * m_s)                  # (B, T, 4, N, N)
        z_t = zero_softmax(a_t * m_t)                  # (B, N, 4, T, T)
        record("adjacency_spatial", z_s)
        record("adjacency_temporal", z_t)

        x = v[..., 1:]                                 # (B, T, N, 2 + C)
        h = self.gcn_st_spatial(x.unsqueeze(2), z_s)   # (B, T, 4, N, 16)
        st = self.gcn_st_temporal(h.permute(0, 3, 2, 1, 4), z_t)  # (B, N, 4, T, 16)
        g = self.gcn_ts_temporal(x.permute(0, 2, 1, 3).unsqueeze(2), z_t)  # (B, N, 4, T, 16)
        ts = self.gcn_ts_spatial(g.permute(0, 3, 2, 1, 4), z_s).permute(0, 3, 2, 1, 4)  # (B, N, 4, T, 16)
        record("gcn_spatial_temporal", st)
        record("gcn_temporal_spatial", ts)
        hidden = self.head_mix(st.reshape(b * n, HEADS, t_len, GCN_WIDTH)).view(b, n, HEADS, t_len, GCN_WIDTH) + ts
        record("gcn_fused", hidden)

        features = self.tcn[0](hidden.permute(0, 1, 3, 2, 4).reshape(b * n, t_len, HEADS, GCN_WIDTH))
        for block in self.tcn[1:]:
            features = block(features) + features      # (B*N, 12, 4, 16)
        features = features.view(b, n, self.pred_len, HEADS, GCN_WIDTH)
        record("tcn_output", features)
        raw = self.output(features)                    # (B, N, 12, 4, 5)
        record("head_per_head", raw)
        out = raw.mean(dim=-2).permute(0, 2, 1, 3).contiguous()  # (B, 12, N, 5)
        record("output", out)
        return out


def features_from_window(rel_obs: torch.Tensor, class_ids: Optional[torch.Tensor], class_features: bool) -> torch.Tensor:
    """V (T, N, 3 + C) from observed displacements rel_obs (N, T, 2) float32 and class ids (N,)."""
    n, t_len, _ = rel_obs.shape
    step = torch.arange(1, t_len + 1, dtype=torch.float32).view(t_len, 1, 1).expand(t_len, n, 1)
    parts = [step, rel_obs.permute(1, 0, 2)]
    if class_features:
        onehot = torch.nn.functional.one_hot(class_ids.long(), NUM_CLASSES).to(torch.float32)
        parts.append(onehot.unsqueeze(0).expand(t_len, n, NUM_CLASSES))
    return torch.cat(parts, dim=-1)


# Released Multiclass-SGCN checkpoint names -> this module's names. Stored tensors the forward
# does not use map to None and are listed by load_official().
_OFFICIAL_PREFIXES: Tuple[Tuple[str, Optional[str]], ...] = (
    ("sparse_weighted_adjacency_matrices.spatial_attention.embedding1.", "spatial_attn.motion_embed."),
    ("sparse_weighted_adjacency_matrices.spatial_attention.embedding2.", "spatial_attn.class_embed."),
    ("sparse_weighted_adjacency_matrices.spatial_attention.embedding.", None),
    ("sparse_weighted_adjacency_matrices.spatial_attention.", "spatial_attn."),
    ("sparse_weighted_adjacency_matrices.temporal_attention.embedding1.", "temporal_attn.motion_embed."),
    ("sparse_weighted_adjacency_matrices.temporal_attention.embedding2.", "temporal_attn.class_embed."),
    ("sparse_weighted_adjacency_matrices.temporal_attention.embedding.", None),
    ("sparse_weighted_adjacency_matrices.temporal_attention.", "temporal_attn."),
    ("sparse_weighted_adjacency_matrices.spa_fusion.conv.0.", "fusion_conv."),
    ("sparse_weighted_adjacency_matrices.spa_fusion.conv.1.", "fusion_prelu."),
    ("sparse_weighted_adjacency_matrices.interaction_mask.spatial_asymmetric_convolutions.", "spatial_mask_layers."),
    ("sparse_weighted_adjacency_matrices.interaction_mask.temporal_asymmetric_convolutions.", "temporal_mask_layers."),
    ("stsgcn.spatial_temporal_sparse_gcn.0.", "gcn_st_spatial."),
    ("stsgcn.spatial_temporal_sparse_gcn.1.", "gcn_st_temporal."),
    ("stsgcn.temporal_spatial_sparse_gcn.0.", "gcn_ts_temporal."),
    ("stsgcn.temporal_spatial_sparse_gcn.1.", "gcn_ts_spatial."),
    ("fusion_.", "head_mix."),
    ("tcns.", "tcn."),
    ("output.", "output."),
)
_OFFICIAL_LEAVES = (("conv1.", "conv3x1."), ("conv2.", "conv1x3."), ("activation.", "prelu."),
                    ("embedding.", "linear."))


# The released SGCN (shuaishiliu/SGCN) stores the same modules under the same names, except that its
# attention has one embedding, the motion embedding, which the forward uses.
_SGCN_OFFICIAL_PREFIXES: Tuple[Tuple[str, Optional[str]], ...] = tuple(
    (prefix, "spatial_attn.motion_embed." if prefix.endswith("spatial_attention.embedding.")
     else "temporal_attn.motion_embed." if prefix.endswith("temporal_attention.embedding.") else target)
    for prefix, target in _OFFICIAL_PREFIXES if not prefix.endswith(("embedding1.", "embedding2.")))


def official_name(key: str, class_features: bool = True) -> Optional[str]:
    """Our name of a released checkpoint's tensor: Multiclass-SGCN's (class_features) or SGCN's."""
    for prefix, target in (_OFFICIAL_PREFIXES if class_features else _SGCN_OFFICIAL_PREFIXES):
        if key.startswith(prefix):
            if target is None:
                return None
            rest = key[len(prefix):]
            for old, new in _OFFICIAL_LEAVES:
                rest = rest.replace(old, new)
            if target == "tcn.":
                # tcns.<k>.0.weight -> tcn.<k>.conv.weight ; tcns.<k>.1.weight -> tcn.<k>.prelu.weight
                k, layer, leaf = rest.split(".", 2)
                rest = f"{k}.{'conv' if layer == '0' else 'prelu'}.{leaf}"
            return target + rest
    raise KeyError(f"unmapped checkpoint tensor {key}")


def load_official(model: SGCN, state: Dict[str, torch.Tensor]):
    """Loads a released Multiclass-SGCN or SGCN state dict (by model.class_features). Returns the
    stored names the forward does not use.

    Strict: every module parameter must be filled and every stored tensor must be mapped or listed.
    """
    mapped = {}
    unused = []
    for key, value in state.items():
        name = official_name(key, model.class_features)
        if name is None:
            unused.append(key)
        else:
            mapped[name] = value
    missing, unexpected = model.load_state_dict(mapped, strict=False)
    if missing or unexpected:
        raise KeyError(f"checkpoint does not fit the module: missing {missing}, unexpected {unexpected}")
    return sorted(unused)


def official_model(state: Dict[str, torch.Tensor]):
    """A module for a released checkpoint, loaded: Multiclass-SGCN (class embeddings, adaptive
    mask) when it stores class embeddings, else SGCN (fixed 0.5 mask). Returns (model, unused)."""
    multiclass = any(".embedding2." in key for key in state)
    model = SGCN(class_features=multiclass, mask="adaptive" if multiclass else "fixed")
    return model, load_official(model, state)

"""UniEdge's goal retrieval, both protocols (docs/models.md "Goal retrieval as released").

The expert set: every 20-step trajectory of a split's training files, in the 24 rotations the
released training loader makes.
  - Each file's (x, y) are turned about the world origin by 0, 15, ..., 345 degrees.
  - Only then are they rounded to 4 decimals.
  - Windows are 20 consecutive unique frames, and an agent counts when its first and last rows in
    the window are 20 frames apart.
  - Windows with a single agent count too: the training loader keeps every window with at least
    one agent, unlike the standard test loader's two.
  - Displacements are float32 values, as the loader's tensors hold them.
The files are taken in name order (the released loader uses directory order).

Retrieval (GoalRetriever): the query's feature is np.gradient of its displacements with spacing
0.6 (published: over all 20 steps, so step 7 reads step 8; deployable: over the 8 observed steps),
its first 8 steps matched against every expert's by normalised soft-DTW (gamma 2); the 100 nearest
(stable order) are clustered by their final-step displacement with scikit-learn's KMeans
(k-means++, one init, random_state 0), as the released test does.
"""
from __future__ import annotations

import os
from typing import List, Optional

import numpy as np

SEQ_LEN = 20
OBS_LEN = 8
ROTATIONS_DEG = tuple(range(0, 360, 15))
GAMMA = 2.0
RETRIEVED = 100
PROTOCOLS = ("published", "deployable")


def _file_rows(path: str) -> np.ndarray:
    rows = np.loadtxt(path, ndmin=2)
    return rows[:, :4]


def _trajectory_rows(rows: np.ndarray) -> List[np.ndarray]:
    """Row indices (20,) of every (window, agent) that spans the window, windows in order, agents
    by ascending id."""
    frames = np.unique(rows[:, 0])
    frame_index = np.searchsorted(frames, rows[:, 0])
    out = []
    for start in range(0, len(frames) - SEQ_LEN + 1):
        in_window = np.nonzero((frame_index >= start) & (frame_index < start + SEQ_LEN))[0]
        for agent in np.unique(rows[in_window, 1]):
            mine = in_window[rows[in_window, 1] == agent]
            steps = frame_index[mine] - start
            if steps.min() == 0 and steps.max() == SEQ_LEN - 1:
                if mine.shape[0] != SEQ_LEN:
                    # The released loader would fail on this agent (its rows do not fill the window).
                    raise ValueError(f"agent {agent} spans window {start} with {mine.shape[0]} rows")
                out.append(mine[np.argsort(steps, kind="stable")])
    return out


def expert_set(train_dir: str) -> np.ndarray:
    """(M, 20, 2) float64 displacements (zero at step 0) of the split's expert trajectories: for
    each file in name order, each rotation, each window and agent."""
    chunks = []
    for name in sorted(f for f in os.listdir(train_dir) if f.endswith(".txt")):
        rows = _file_rows(os.path.join(train_dir, name))
        index = np.array(_trajectory_rows(rows), dtype=np.int64).reshape(-1, SEQ_LEN)
        xy = rows[:, 2:4]
        for degrees in ROTATIONS_DEG:
            alpha = degrees * np.pi / 180
            rotation = np.array([[np.cos(alpha), -np.sin(alpha)], [np.sin(alpha), np.cos(alpha)]])
            turned = np.around((rotation @ xy.T).T, 4)
            positions = turned[index]  # (m, 20, 2)
            rel = np.zeros_like(positions)
            rel[:, 1:] = positions[:, 1:] - positions[:, :-1]
            chunks.append(rel.astype(np.float32).astype(np.float64))
    return np.concatenate(chunks, axis=0)


def gradient_features(rel: np.ndarray, steps: int = 8) -> np.ndarray:
    """np.gradient of the displacements along time with spacing 0.6, as the released retrieval
    computes it, then the first `steps` steps. Over a whole 20-step trajectory (published), the
    central difference at step 7 reads step 8, the first future one; over the 8 observed steps
    only (deployable) it does not. rel: (..., T, 2)."""
    return np.gradient(rel, 0.6, axis=-2)[..., :steps, :]


def _softmin3(x: np.ndarray, y: np.ndarray, z: np.ndarray, gamma: float) -> np.ndarray:
    low = np.minimum(np.minimum(x, y), z)
    total = np.exp((low - x) / gamma) + np.exp((low - y) / gamma) + np.exp((low - z) / gamma)
    return low - gamma * np.log(total)


def _soft_dtw(ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray, gamma: float) -> np.ndarray:
    """The recurrence between sequences given by components, (La, M) and (Lb, M) arrays (a row per
    step, a column per pair; broadcasting lets one side be a single sequence): R(La, Lb) per pair.
    The cost of each cell is formed when it is needed, never as an (M, La, Lb) table. The borders
    are +inf, so every cell has a finite option (exp(-inf) = 0)."""
    la, lb = ax.shape[0], bx.shape[0]
    m = max(ax.shape[1], bx.shape[1])
    r = np.full((la + 1, lb + 1, m), np.inf)
    r[0, 0] = 0.0
    with np.errstate(invalid="ignore"):
        for i in range(1, la + 1):
            for j in range(1, lb + 1):
                dx = ax[i - 1] - bx[j - 1]
                dy = ay[i - 1] - by[j - 1]
                r[i, j] = dx * dx + dy * dy + _softmin3(r[i - 1, j - 1], r[i - 1, j], r[i, j - 1], gamma)
    return r[la, lb]


def _softmin3_f32(x: np.ndarray, y: np.ndarray, z: np.ndarray, gamma: np.float32) -> np.ndarray:
    """core's softmin3 (goals.cpp) in float32: m the least, the finite terms' det::exp summed in
    argument order, m - gamma * det::log(sum); +inf when all three are."""
    from .philox import det_exp, det_log
    f32 = np.float32
    low = np.minimum(np.minimum(x, y), z)
    total = np.zeros_like(low)
    with np.errstate(invalid="ignore"):
        for v in (x, y, z):
            total = total + np.where(v != np.inf, det_exp(np.where(v != np.inf, (low - v) / gamma, f32(0.0))), f32(0.0))
        finite = low != np.inf
        out = low - gamma * det_log(np.where(finite, total, f32(1.0)))
    return np.where(finite, out, f32(np.inf)).astype(f32)


def soft_dtw_f32(a: np.ndarray, b: np.ndarray, gamma: float) -> np.ndarray:
    """core's goals::soft_dtw between a (La, 2) and each of b (M, Lb, 2), float32 bit for bit (the
    C++'s cell order, cost dx * dx + dy * dy, det::exp / det::log)."""
    f32 = np.float32
    g = f32(gamma)
    # a: one sequence (La, 2) against every b, or one per b (M, La, 2).
    ax = (a[:, 0] if a.ndim == 2 else np.ascontiguousarray(a[..., 0].T)).astype(f32)
    ay = (a[:, 1] if a.ndim == 2 else np.ascontiguousarray(a[..., 1].T)).astype(f32)
    bx, by = np.ascontiguousarray(b[..., 0].T, dtype=f32), np.ascontiguousarray(b[..., 1].T, dtype=f32)
    la, lb, m = ax.shape[0], bx.shape[0], bx.shape[1]
    r = np.full((la + 1, lb + 1, m), np.inf, dtype=f32)
    r[0, 0] = 0.0
    for i in range(1, la + 1):
        for j in range(1, lb + 1):
            dx = ax[i - 1] - bx[j - 1]
            dy = ay[i - 1] - by[j - 1]
            r[i, j] = (dx * dx + dy * dy) + _softmin3_f32(r[i - 1, j - 1], r[i - 1, j], r[i, j - 1], g)
    return r[la, lb]


def _components(seqs: np.ndarray):
    """(M, L, 2) -> two contiguous (L, M) arrays."""
    return np.ascontiguousarray(seqs[..., 0].T), np.ascontiguousarray(seqs[..., 1].T)


def soft_dtw_batch(a: np.ndarray, b: np.ndarray, gamma: float) -> np.ndarray:
    """Soft-DTW between a (La, 2) and each of b (M, Lb, 2), squared Euclidean cost, float64:
    R(i, j) = d(i-1, j-1) + softmin_gamma(R(i-1, j-1), R(i-1, j), R(i, j-1)), R(0, 0) = 0 and the
    other borders +inf; the same recurrence as core's goals::soft_dtw."""
    bx, by = _components(b)
    return _soft_dtw(a[:, 0:1], a[:, 1:2], bx, by, gamma)


def soft_dtw_self_batch(b: np.ndarray, gamma: float) -> np.ndarray:
    """soft_dtw(b_k, b_k) for each of b (M, L, 2)."""
    bx, by = _components(b)
    return _soft_dtw(bx, by, bx, by, gamma)


def soft_dtw_divergence_batch(a: np.ndarray, b: np.ndarray, gamma: float,
                              b_self: Optional[np.ndarray] = None) -> np.ndarray:
    """soft_dtw(a, b) - (soft_dtw(a, a) + soft_dtw(b, b)) / 2 for each b (normalised soft-DTW, 0
    for b == a); b_self may hold the experts' own terms, computed once."""
    if b_self is None:
        b_self = soft_dtw_self_batch(b, gamma)
    a_self = soft_dtw_batch(a, a[None], gamma)[0]
    return soft_dtw_batch(a, b, gamma) - 0.5 * (a_self + b_self)


def query_features(rel: np.ndarray, protocol: str) -> np.ndarray:
    """(N, 20, 2) test displacements -> (N, 8, 2) float64 matching features. The released test
    takes np.gradient of its float32 tensor in float32; the deployable one never sees steps >= 8."""
    rel = rel.astype(np.float32)
    return gradient_features(rel if protocol == "published" else rel[:, :OBS_LEN]).astype(np.float64)


def expert_features(experts: np.ndarray, protocol: str) -> np.ndarray:
    """(M, 20, 2) experts -> (M, 8, 2) features, in float64 as the released code computes them."""
    return gradient_features(experts if protocol == "published" else experts[:, :OBS_LEN])


def query_features_f32(positions: np.ndarray, protocol: str) -> np.ndarray:
    """core's goals::matching_feature of (N, 20, 2) positions in float32 (displacements of the
    float32 positions), the C++ tool's query features: over 8 steps (deployable) or 20 (published)."""
    p = positions.astype(np.float32)
    if protocol != "published":
        p = p[:, :OBS_LEN]
    rel = np.zeros_like(p)
    rel[:, 1:] = p[:, 1:] - p[:, :-1]
    return gradient_features(rel)


class GoalRetriever:
    """The expert set's features and soft-DTW self terms, computed once per split and protocol.
    arithmetic "float64": the released test's (numpy float64); "float32": core's goal retrieval bit
    for bit (float32 features, soft-DTW with det::exp / det::log), the C++ tool's neighbours."""

    def __init__(self, experts: np.ndarray, protocol: str, arithmetic: str = "float64"):
        if protocol not in PROTOCOLS:
            raise ValueError(f"protocol must be one of {PROTOCOLS}, not {protocol!r}")
        self.protocol = protocol
        self.arithmetic = arithmetic
        self.finals = experts[:, -1]
        if arithmetic == "float32":
            self.features = expert_features(experts.astype(np.float32), protocol)
            self.self_terms = soft_dtw_f32(self.features, self.features, GAMMA)
        else:
            self.features = expert_features(experts, protocol)
            self.self_terms = soft_dtw_self_batch(self.features, GAMMA)

    def nearest(self, feature: np.ndarray, count: int = RETRIEVED) -> np.ndarray:
        """Indices of the `count` experts nearest to one (8, 2) feature, nearest first (ties in
        expert order)."""
        if self.arithmetic == "float32":
            f = feature.astype(np.float32)
            own = soft_dtw_f32(f, f[None], GAMMA)[0]
            divergence = soft_dtw_f32(f, self.features, GAMMA) - np.float32(0.5) * (own + self.self_terms)
        else:
            divergence = soft_dtw_divergence_batch(feature, self.features, GAMMA, self.self_terms)
        return np.argsort(divergence, kind="stable")[:count]

    def centres(self, nearest: np.ndarray, k: int, kmeans: str = "sklearn"):
        """k-means of the retrieved experts' final-step displacements: (centres (k, 2), cluster
        sizes (k,)). kmeans "sklearn": as scikit-learn returns them (the released test); "ours":
        core's goals::goal_hypotheses bit for bit (ours_kmeans.py: the C++'s goals from the same
        retrieved entries), ordered by cluster size."""
        if kmeans == "ours":
            from .ours_kmeans import goal_hypotheses
            return goal_hypotheses(self.finals[nearest].astype(np.float32), k)
        import warnings
        from sklearn.cluster import KMeans
        from sklearn.exceptions import ConvergenceWarning
        with warnings.catch_warnings():
            # Fewer distinct final displacements than k: scikit-learn repeats centres, as it did
            # for the released test; say nothing.
            warnings.simplefilter("ignore", ConvergenceWarning)
            fit = KMeans(n_clusters=k, n_init="auto", random_state=0).fit(self.finals[nearest])
        return fit.cluster_centers_, np.bincount(fit.labels_, minlength=k)

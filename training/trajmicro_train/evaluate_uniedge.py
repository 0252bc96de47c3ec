"""Evaluation of UniEdge's PyTorch reference, both protocols, both samplers.

    /usr/bin/python3 -m trajmicro_train.evaluate_uniedge --data ../../shared/data/eth-ucy/eth \
        --protocol published --sampler released --seeds 5

Protocols (docs/models.md "Goal retrieval as released"; uniedge_goals.GoalRetriever):
  published   the released test: matching feature over all 20 steps, the goal is the k-means
              centre nearest the agent's TRUE final-step displacement; one forward, K = 20 samples.
              It looks at the future: only to compare with the paper.
  deployable  feature over the 8 observed steps; every one of the --goals K centres (k-means with
              K clusters of the 100 retrieved) is one hypothesis: one forward and one sample each,
              best-of-K over them. Hypotheses are ordered by cluster size, largest first.
Samplers:
  released    per scene, the K centres of k-means (scikit-learn, 10 inits) over 1000 standard
              normal draws, x 0.8, shared by all agents and steps (sample k: mu + chol(S) r_k);
  iid         every step of every sample drawn independently (the SGCN family's sampler).
Each seed is one forward per hypothesis and one set of samples: the placeholder is the counter-based
draw of philox.placeholder(seed, window, agents, hypothesis); the samplers' normals come from
numpy / torch generators seeded by the seed. mean_traj is hypothesis 0's mean trajectory.
Retrieved goals are cached per split, protocol and K (--cache).
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import time
from typing import Dict, List

import numpy as np
import torch

from . import data as tdata
from . import philox, safetensors_io
from .evaluate import agent_errors, sample_futures
from .uniedge import UniEdge, load_official
from .uniedge_goals import GoalRetriever, expert_set, query_features, query_features_f32

METRICS = ("best_of_k.ade", "best_of_k.fde", "mean_of_k.ade", "mean_of_k.fde", "mean_traj.ade", "mean_traj.fde")


def official_model(path: str):
    tensors, _ = safetensors_io.load(path)
    model = UniEdge().eval()
    unused = load_official(model, {k: torch.from_numpy(v.copy()) for k, v in tensors.items()})
    return model, unused


# A goal database entry on the device: 8 feature points, the soft-DTW self term, the final step.
DATABASE_ENTRY_FLOATS = 8 * 2 + 1 + 2


def database_subset(count: int, size: int) -> np.ndarray:
    """Rows of the expert set kept in a database of `size` entries (0: all): entry j is expert
    floor(j * count / size), evenly spaced in expert order, the rule the generator's device database
    follows (codegen/models/uniedge: database_experts)."""
    if size <= 0 or size >= count:
        return np.arange(count)
    return np.arange(size, dtype=np.int64) * count // size


def retrieve_goals(windows: List[tdata.Window], train_dir: str, protocol: str, k: int,
                   cache_dir: str, progress: bool, database: int = 0, kmeans: str = "sklearn") -> List[np.ndarray]:
    """Per window (N, H, 2) goals: H = 1 (published) or k (deployable). The 100 nearest experts of
    every agent (the slow part: soft-DTW against every expert) are cached per split, protocol and
    database size (database: keep that many experts, database_subset; 0 keeps all). kmeans "ours"
    clusters as the C++ does (ours_kmeans.py) and picks the published goal as the C++ tool does: the
    centre nearest, in float32, to the float32 difference of the last two true positions."""
    experts = expert_set(train_dir)
    arithmetic = "float32" if kmeans == "ours" else "float64"
    retriever = GoalRetriever(experts[database_subset(len(experts), database)], protocol, arithmetic)
    retriever.cache_tag = (f"db{database}" if database else "") + ("f32" if arithmetic == "float32" else "")
    nearest = _nearest_experts(windows, retriever, train_dir, cache_dir, progress)
    goals = []
    for w, near in zip(windows, nearest):
        truth_final = w.displacements()[:, -1].astype(np.float32).astype(np.float64)
        positions32 = w.positions.astype(np.float32)
        final32 = positions32[:, -1] - positions32[:, -2]
        per_agent = []
        for i in range(w.num_agents):
            centres, sizes = retriever.centres(near[i], 20 if protocol == "published" else k, kmeans)
            if protocol == "published" and kmeans == "ours":
                d = centres - final32[i]
                choice = int(np.argmin(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]))
                per_agent.append(centres[choice:choice + 1])
            elif protocol == "published":
                choice = int(np.argmin(np.linalg.norm(centres - truth_final[i], axis=1)))
                per_agent.append(centres[choice:choice + 1])
            else:
                per_agent.append(centres[np.argsort(-sizes, kind="stable")])
        goals.append(np.stack(per_agent).astype(np.float32))
    return goals


def _nearest_experts(windows: List[tdata.Window], retriever: GoalRetriever, train_dir: str, cache_dir: str,
                     progress: bool) -> List[np.ndarray]:
    names = "|".join(f"{w.file}:{w.start_index}" for w in windows)
    tag = getattr(retriever, "cache_tag", "")
    key = hashlib.sha256(f"{os.path.abspath(train_dir)}|{retriever.protocol}|{tag}{names}".encode()).hexdigest()[:16]
    path = os.path.join(cache_dir, f"uniedge_nearest_{retriever.protocol}_{key}.npz")
    if os.path.exists(path):
        with np.load(path) as f:
            return [f[str(i)] for i in range(len(windows))]
    nearest, began = [], time.time()
    for wi, w in enumerate(windows):
        if retriever.arithmetic == "float32":
            features = query_features_f32(w.positions, retriever.protocol)
        else:
            features = query_features(w.displacements(), retriever.protocol)
        nearest.append(np.stack([retriever.nearest(f) for f in features]))
        if progress:
            print(f"\rretrieval {wi + 1}/{len(windows)} windows, {time.time() - began:.0f} s", end="", file=sys.stderr)
    if progress:
        print(file=sys.stderr)
    os.makedirs(cache_dir, exist_ok=True)
    np.savez(path + ".tmp.npz", **{str(i): n for i, n in enumerate(nearest)})
    os.replace(path + ".tmp.npz", path)
    return nearest


def ours_released_points(seed: int, window: int, k: int) -> np.ndarray:
    """The C++'s released sampler (core/include/trajmicro/released_sampler.hpp) bit for bit: 1000
    Philox normals keyed (seed; window, 0xFFFFFFFF, 0x40000000, j), our k-means (10 inits, 300
    iterations, seed = the sampling seed), x 0.8."""
    from .ours_kmeans import kmeans
    counter = np.zeros((1000, 4), dtype=np.uint32)
    counter[:, 0] = window
    counter[:, 1] = 0xFFFFFFFF
    counter[:, 2] = 0x40000000
    counter[:, 3] = np.arange(1000, dtype=np.uint32)
    z0, z1 = philox.standard_normal_pairs(philox.philox4x32_10(counter, seed))
    centres, _ = kmeans(np.stack([z0, z1], axis=1), k, seed, max_iterations=300, inits=10)
    return centres * np.float32(0.8)


def released_sampler_points(rng: np.random.RandomState, k: int) -> np.ndarray:
    """The released RandomSampler for one scene: k-means centres of 1000 normal draws, x 0.8."""
    from sklearn.cluster import KMeans
    draws = rng.normal(size=(1000, 2))
    return KMeans(n_clusters=k, n_init=10, random_state=rng).fit(draws).cluster_centers_ * 0.8


def sample_with_points(head: torch.Tensor, last_obs: torch.Tensor, points: np.ndarray) -> torch.Tensor:
    """head (12, N, 5), points (S, 2) -> (S, 12, N, 2): sample s = mu + chol(S) r_s at every step."""
    r = torch.from_numpy(points).float()[:, None, None, :]
    mean = head[..., 0:2]
    sx, sy, rho = torch.exp(head[..., 2]), torch.exp(head[..., 3]), torch.tanh(head[..., 4])
    dx = mean[..., 0] + sx * r[..., 0]
    dy = mean[..., 1] + sy * (rho * r[..., 0] + torch.sqrt(1.0 - rho * rho) * r[..., 1])
    return last_obs + torch.cumsum(torch.stack([dx, dy], dim=-1), dim=1)


@torch.no_grad()
def evaluate(model: UniEdge, windows: List[tdata.Window], goals: List[np.ndarray], protocol: str, sampler: str,
             k: int, seed: int, kmeans: str = "sklearn") -> Dict[str, float]:
    began = time.time()
    rng = np.random.RandomState(seed)
    generator = torch.Generator().manual_seed(seed)
    sums, agents = np.zeros(6), 0
    for wi, w in enumerate(windows):
        n = w.num_agents
        observed = torch.from_numpy(w.positions[:, :tdata.OBS_LEN]).float()
        last_obs = observed[:, -1]
        truth = torch.from_numpy(w.positions[:, tdata.OBS_LEN:].transpose(1, 0, 2)).float().numpy()
        hypotheses = goals[wi].shape[1]
        heads = [model(observed, torch.from_numpy(goals[wi][:, h]),
                       torch.from_numpy(philox.placeholder(seed, wi, n, forward=h))) for h in range(hypotheses)]
        if sampler != "released":
            points = None
        elif kmeans == "ours":
            points = ours_released_points(seed, wi, k)
        else:
            points = released_sampler_points(rng, k)
        if protocol == "published":  # one head, k samples
            pred = sample_with_points(heads[0], last_obs, points) if points is not None else \
                sample_futures(heads[0], last_obs, k, generator)
        else:  # one sample per hypothesis
            pred = torch.cat([sample_with_points(head, last_obs, points[h:h + 1]) if points is not None else
                              sample_futures(head, last_obs, 1, generator) for h, head in enumerate(heads)])
        best_ade, best_fde, mean_ade, mean_fde = agent_errors(pred.numpy(), truth, 1.0)
        mean_traj = (last_obs + torch.cumsum(heads[0][..., 0:2], dim=0))[None].numpy()
        traj_ade, traj_fde, _, _ = agent_errors(mean_traj, truth, 1.0)
        sums += [best_ade.sum(), best_fde.sum(), mean_ade.sum(), mean_fde.sum(), traj_ade.sum(), traj_fde.sum()]
        agents += n
    out = {key: float(v / agents) for key, v in zip(METRICS, sums)}
    out.update({"windows": len(windows), "agents": agents, "seed": seed, "wall_s": time.time() - began})
    return out


def summarize(runs: List[Dict[str, float]]) -> Dict[str, float]:
    out = {"windows": runs[0]["windows"], "agents": runs[0]["agents"], "seeds": len(runs)}
    for key in METRICS:
        values = np.array([r[key] for r in runs])
        out[key] = float(values.mean())
        out[key + "_std"] = float(values.std(ddof=1)) if len(values) > 1 else 0.0
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--official", default=None, help="UniEdge checkpoint (.safetensors); default: "
                        "../../shared/checkpoints/uniedge-eth/val_best.safetensors")
    parser.add_argument("--data", required=True, help="split folder with train/ (experts) and test/")
    parser.add_argument("--part", default="test", choices=("test", "val"))
    parser.add_argument("--protocol", default="deployable", choices=("published", "deployable"))
    parser.add_argument("--sampler", default="released", choices=("released", "iid"))
    parser.add_argument("--goals", type=int, default=20, help="K: samples (published) or goal hypotheses")
    parser.add_argument("--database", type=int, default=0,
                        help=f"keep this many experts (a device goal database: {DATABASE_ENTRY_FLOATS * 4} bytes each; "
                             "0: the whole expert set)")
    parser.add_argument("--kmeans", default="sklearn", choices=("sklearn", "ours"),
                        help="sklearn: the released test's clustering (goals and released sampler); ours: the C++'s, "
                             "bit for bit (ours_kmeans.py), to compare with trajmicro eval")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0, help="first seed")
    parser.add_argument("--cache", default="cache", help="folder for retrieved goals")
    parser.add_argument("--limit", type=int, default=0, help="only the first N windows (0: all)")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)

    torch.set_num_threads(args.threads)
    here = os.path.dirname(os.path.abspath(__file__))
    checkpoint = args.official or os.path.join(here, "..", "..", "..", "shared", "checkpoints", "uniedge-eth",
                                               "val_best.safetensors")
    model, unused = official_model(checkpoint)
    windows = tdata.load_split(os.path.join(args.data, args.part))
    if args.limit:
        windows = windows[:args.limit]
    goals = retrieve_goals(windows, os.path.join(args.data, "train"), args.protocol, args.goals, args.cache,
                           progress=not args.json, database=args.database, kmeans=args.kmeans)
    runs = [evaluate(model, windows, goals, args.protocol, args.sampler, args.goals, args.seed + s, args.kmeans)
            for s in range(args.seeds)]
    summary = summarize(runs)
    summary.update({"protocol": args.protocol, "sampler": args.sampler, "goals": args.goals, "kmeans": args.kmeans,
                    "database_entries": args.database, "per_seed": runs,
                    "unused_checkpoint_tensors": unused})
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(f"{summary['windows']} windows, {summary['agents']} agents, protocol {args.protocol}, sampler "
          f"{args.sampler}, K = {args.goals}, database {args.database or 'all experts'}, "
          f"seeds {args.seed}..{args.seed + args.seeds - 1}, torch {torch.__version__}")
    for key in METRICS:
        print(f"  {key:14s} {summary[key]:9.4f} +- {summary[key + '_std']:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""UniEdge's PyTorch reference: the released checkpoint loads with every stored tensor accounted
for, and each quirk of docs/models.md ("UniEdge") holds, one test each."""
import os

import numpy as np
import pytest
import torch

from conftest import DATA, SHARED
from trajmicro_train import data as tdata
from trajmicro_train import safetensors_io
from trajmicro_train.uniedge_goals import (expert_set, gradient_features, soft_dtw_batch, soft_dtw_divergence_batch,
                                           soft_dtw_self_batch)
from trajmicro_train.uniedge import (DIST_EPS, NUM_PATCHES, PATCH_LEN, WIDTH, GATv2, NodeGCN, UniEdge, load_official,
                                     patch_edges, step_angles)

CHECKPOINT = os.path.join(SHARED, "checkpoints", "uniedge-eth", "val_best.safetensors")
have_checkpoint = pytest.mark.skipif(not os.path.isfile(CHECKPOINT), reason="UniEdge checkpoint absent")
have_data = pytest.mark.skipif(not os.path.isdir(os.path.join(DATA, "eth-ucy")), reason="benchmark data absent")

EXPECTED_UNUSED_PREFIXES = {"BN", "MPNN", "NodeGCN.layer_norm", "cls_head", "embedding", "embedding_traj",
                            "graph_construction", "ln", "nei_embedding", "reg_head", "single_step_placeholder",
                            "step_placeholder", "traj_embedding", "traj_transform"}


def official():
    tensors, _ = safetensors_io.load(CHECKPOINT)
    state = {k: torch.from_numpy(v.copy()) for k, v in tensors.items()}
    model = UniEdge().eval()
    return model, load_official(model, state), state


def random_scene(n, seed=0, spread=3.0):
    g = torch.Generator().manual_seed(seed)
    start = torch.rand(n, 1, 2, generator=g) * spread
    steps = torch.randn(n, 8, 2, generator=g) * 0.3
    steps[:, 0] = 0
    return start + steps.cumsum(dim=1), torch.randn(n, 2, generator=g) * 0.5, torch.randn(n, WIDTH, generator=g)


@have_checkpoint
def test_checkpoint_loads_and_every_stored_tensor_is_accounted_for():
    model, unused, state = official()
    for key in unused:
        assert any(key == p or key.startswith(p + ".") for p in EXPECTED_UNUSED_PREFIXES), key
    assert set(state) - set(unused) == set(model.state_dict())
    assert len(unused) == 34


def test_edges_are_strict_explicit_and_row_major():
    # Three nodes: 0-1 at 1.0 m, 0-2 at 2 - 1e-6 (d = dist + 1e-6 = 2.0: not < 2), 1-2 at 1 - 1e-6.
    p = torch.tensor([[0.0, 0.0], [1.0, 0.0], [2.0 - 1e-6, 0.0]], dtype=torch.float32)
    edges, d = patch_edges(p)
    pairs = list(zip(edges[0].tolist(), edges[1].tolist()))
    assert pairs == [(0, 1), (1, 0), (1, 2), (2, 1)]  # by src, then dst; no self loops
    assert torch.equal(d[0], torch.tensor(1.0, dtype=torch.float32) + DIST_EPS)
    far = torch.tensor([[0.0, 0.0], [0.0, 2.5]])
    assert patch_edges(far)[0].shape == (2, 0)


def test_same_agent_steps_inside_a_patch_are_linked():
    positions, goal, placeholder = random_scene(1)
    positions = torch.zeros(1, 8, 2)  # one agent standing still: its 3 nodes per patch coincide
    inter = {}
    with torch.no_grad():
        UniEdge().eval()(positions, goal, placeholder, inter)
    for patch in inter["patches"]:
        assert patch["edges"].shape[1] == PATCH_LEN * (PATCH_LEN - 1)


def test_gatv2_node_without_incoming_edges_gets_the_bias():
    torch.manual_seed(1)
    gat = GATv2().eval()
    with torch.no_grad():
        gat.bias.copy_(torch.randn(WIDTH))
        x = torch.randn(3, WIDTH)
        out = gat(x, torch.tensor([[0], [1]]))  # only 0 -> 1
    assert torch.equal(out[0], gat.bias)
    assert torch.equal(out[2], gat.bias)
    # One incoming edge: alpha = 1, so h_1 = lin_l(x_0) + bias.
    assert torch.allclose(out[1], gat.lin_l(x[0]) + gat.bias, atol=1e-6)


def test_fusion_weights_follow_the_flattened_order_not_the_edge():
    # Two edges 0->1 and 1->2 with outputs w = [[2, 3], [5, 7]]. The doubled list is 0->1, 1->2,
    # 1->0, 2->1 and takes the flat weights 2, 3, 5, 7 in that order: the reversed copy of edge 0
    # gets 5, not its own second output 3.
    gcn = NodeGCN().eval()
    with torch.no_grad():
        gcn.lin.weight.copy_(torch.eye(WIDTH))
        gcn.bias.zero_()
        h = torch.zeros(3, WIDTH)
        h[0, 0], h[1, 1], h[2, 2] = 1.0, 1.0, 1.0  # node k's value sits in channel k
        out = gcn(h, torch.tensor([[0, 1], [1, 2]]), torch.tensor([[2.0, 3.0], [5.0, 7.0]]))
    agg = torch.zeros(3, WIDTH)
    agg[1, 0] = 2.0  # 0->1, weight 2
    agg[2, 1] = 3.0  # 1->2, weight 3
    agg[0, 1] = 5.0  # 1->0, weight 5
    agg[1, 2] = 7.0  # 2->1, weight 7
    expected = torch.nn.functional.layer_norm(h + agg, (3, WIDTH), eps=1e-5)
    assert torch.allclose(out, expected, atol=1e-6)


def test_layer_norm_is_over_the_whole_graph():
    gcn = NodeGCN().eval()
    torch.manual_seed(2)
    with torch.no_grad():
        out = gcn(torch.randn(6, WIDTH) * 3 + 1, torch.tensor([[0, 1], [1, 0]]), torch.randn(2, 2))
    assert abs(out.mean().item()) < 1e-5
    assert abs(out.var(unbiased=False).item() - 1.0) < 1e-3
    assert out.mean(dim=1).abs().max() > 1e-3  # rows are not normalised one by one


def test_goal_is_subtracted_from_every_observed_step_and_not_added_back():
    positions, goal, placeholder = random_scene(3)
    inter = {}
    model = UniEdge().eval()
    with torch.no_grad():
        model(positions, goal, placeholder, inter)
        u = inter["u"]
        assert torch.equal(u[:, 0], -goal)
        assert torch.allclose(u[:, 1:], positions[:, 1:] - positions[:, :-1] - goal[:, None], atol=0)
        # The first step's angle compares u[0] with itself: (nearly) zero, not a turn from rest.
        angles = step_angles(u)
        assert (angles[:, 0] < 0.01).all()
        assert torch.allclose(angles[:, 1], step_angles(u[:, :2].flip(1))[:, 1], atol=1e-6)


@have_checkpoint
@have_data
def test_placeholder_moves_the_output_a_little():
    # docs/models.md: ~0.001-0.005 in mu. Over every 10th ETH test window (goal: the last true
    # displacement) the mean |change| of mu between two draws was 0.0005-0.024 m.
    model, _, _ = official()
    windows = tdata.load_split(os.path.join(DATA, "eth-ucy", "eth", "test"))
    g = torch.Generator().manual_seed(0)
    for w in windows[::10]:
        positions = torch.tensor(w.positions[:, :8], dtype=torch.float32)
        goal = torch.tensor(w.positions[:, 19] - w.positions[:, 18], dtype=torch.float32)
        with torch.no_grad():
            a = model(positions, goal, torch.randn(w.num_agents, WIDTH, generator=g))
            b = model(positions, goal, torch.randn(w.num_agents, WIDTH, generator=g))
        shift = (a[..., :2] - b[..., :2]).abs().mean().item()
        assert 0 < shift < 0.05


@have_checkpoint
@have_data
def test_real_eth_windows_give_finite_heads_of_the_right_shape():
    model, _, _ = official()
    windows = tdata.load_split(os.path.join(DATA, "eth-ucy", "eth", "test"))
    g = torch.Generator().manual_seed(0)
    for w in windows[:5]:
        positions = torch.tensor(w.positions[:, :8], dtype=torch.float32)
        goal = torch.tensor(w.positions[:, 19] - w.positions[:, 18], dtype=torch.float32)
        with torch.no_grad():
            head = model(positions, goal, torch.randn(w.num_agents, WIDTH, generator=g))
        assert head.shape == (12, w.num_agents, 5)
        assert torch.isfinite(head).all()
    assert NUM_PATCHES == 6


@have_data
def test_expert_set_is_the_released_training_loaders():
    # docs/models.md: 727,368 trajectories for the ETH split (30,307 windows x agents, 24 rotations).
    experts = expert_set(os.path.join(DATA, "eth-ucy", "eth", "train"))
    assert experts.shape == (727368, 20, 2)
    assert (experts[:, 0] == 0).all()
    # The first file's trajectories come once per rotation, in turn: same step lengths each time
    # (to the 4-decimal rounding), different directions.
    rows = _first_file_trajectories(os.path.join(DATA, "eth-ucy", "eth", "train"))
    a, b = experts[:rows], experts[rows:2 * rows]
    assert np.allclose(np.linalg.norm(a, axis=-1), np.linalg.norm(b, axis=-1), atol=2e-4)
    assert not np.allclose(a, b)


def _first_file_trajectories(train_dir):
    from trajmicro_train.uniedge_goals import _file_rows, _trajectory_rows
    name = sorted(f for f in os.listdir(train_dir) if f.endswith(".txt"))[0]
    return len(_trajectory_rows(_file_rows(os.path.join(train_dir, name))))


def _soft_dtw_scalar(a, b, gamma):
    """The recurrence written cell by cell, for checking the vectorised one."""
    import math
    r = [[math.inf] * (len(b) + 1) for _ in range(len(a) + 1)]
    r[0][0] = 0.0
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            options = [r[i - 1][j - 1], r[i - 1][j], r[i][j - 1]]
            low = min(options)
            total = sum(math.exp(-(o - low) / gamma) for o in options if o != math.inf)
            d = float(((a[i - 1] - b[j - 1]) ** 2).sum())
            r[i][j] = d + low - gamma * math.log(total)
    return r[len(a)][len(b)]


def test_soft_dtw_batch_matches_the_recurrence_and_normalises_to_zero():
    rng = np.random.default_rng(5)
    a = rng.normal(size=(8, 2))
    experts = rng.normal(size=(6, 8, 2))
    batch = soft_dtw_batch(a, experts, 2.0)
    for k in range(6):
        assert abs(batch[k] - _soft_dtw_scalar(a, experts[k], 2.0)) < 1e-9
    assert np.allclose(soft_dtw_self_batch(experts, 2.0), [_soft_dtw_scalar(e, e, 2.0) for e in experts], atol=1e-9)
    divergence = soft_dtw_divergence_batch(a, np.concatenate([a[None], experts]), 2.0)
    assert abs(divergence[0]) < 1e-12 and (divergence[1:] > 0).all()
    # Shorter sequences: length 1 against length 1 is the squared distance.
    assert abs(soft_dtw_batch(a[:1], experts[:, :1], 2.0)[2] - ((a[0] - experts[2, 0]) ** 2).sum()) < 1e-12


def test_gradient_features_peek_at_the_future_only_over_the_whole_track():
    rel = np.zeros((20, 2))
    rel[8] = [1.0, 0.0]  # the first future step moves
    published = gradient_features(rel)  # over all 20 steps
    deployable = gradient_features(rel[:8])  # over the observed steps only
    assert published[7, 0] != 0  # step 7's central difference reads step 8
    assert (deployable == 0).all()


def test_batched_training_forward_is_the_scene_by_scene_forward():
    # Scenes of 1..8 agents, dense enough for hundreds of edges per patch: the training path
    # (disjoint graphs, per-scene doubled weights and LayerNorm, folded edge branch, sparse sums)
    # gives what forward() gives scene by scene, to float rounding; and so do its gradients.
    from trajmicro_train.uniedge import SceneBatch, scene_patch_edges
    torch.manual_seed(3)
    model = UniEdge().train()
    for p in model.parameters():
        torch.nn.init.normal_(p, std=0.1)
    scenes = [random_scene(n, seed=n) for n in (1, 2, 5, 3, 8)]
    reference = torch.cat([model(p, g, ph).permute(1, 0, 2) for p, g, ph in scenes])
    batch = SceneBatch([s[0] for s in scenes], [scene_patch_edges(s[0]) for s in scenes])
    batched = model.forward_batch(batch, torch.cat([s[1] for s in scenes]), torch.cat([s[2] for s in scenes]))
    assert min(p.edges.shape[1] for p in batch.patches) > 100
    assert torch.allclose(batched, reference, atol=1e-5)
    grads = []
    for out in (reference, batched):
        model.zero_grad()
        (out * torch.linspace(-1, 1, out.numel()).view_as(out)).sum().backward()
        grads.append({name: p.grad.clone() for name, p in model.named_parameters()})
    for name, expected in grads[0].items():
        scale = expected.abs().max().item()
        assert (grads[1][name] - expected).abs().max().item() <= 1e-4 * scale + 1e-7, name


def test_folded_edge_branch_is_the_three_layers():
    torch.manual_seed(4)
    model = UniEdge()
    for p in model.parameters():
        torch.nn.init.normal_(p, std=0.2)
    d = torch.rand(50, 1) * 2
    layered = model.EdgeCausal(model.HodgeGCN(model.EdgeEmbed(d)))
    slope, intercept = model.folded_edge_branch()
    assert torch.allclose(d * slope + intercept, layered, atol=1e-5)


def test_retriever_finds_the_query_itself_and_clusters_final_displacements():
    pytest.importorskip("sklearn")
    from trajmicro_train.uniedge_goals import GoalRetriever, query_features
    rng = np.random.default_rng(9)
    experts = (rng.normal(size=(300, 20, 2)) * 0.3).astype(np.float32).astype(np.float64)
    experts[:, 0] = 0
    for protocol in ("published", "deployable"):
        retriever = GoalRetriever(experts, protocol)
        feature = query_features(experts[5:6], protocol)[0]
        nearest = retriever.nearest(feature)
        assert nearest[0] == 5 and len(nearest) == 100 and len(set(nearest.tolist())) == 100
        centres, sizes = retriever.centres(nearest, 20)
        assert centres.shape == (20, 2) and sizes.sum() == 100
    # The deployable feature ignores the future: changing step 8 onwards leaves it as it was.
    changed = experts[5:6].copy()
    changed[:, 8:] += 1.0
    assert np.array_equal(query_features(changed, "deployable"), query_features(experts[5:6], "deployable"))
    assert not np.array_equal(query_features(changed, "published"), query_features(experts[5:6], "published"))


def test_the_goldens_of_our_kmeans_and_retrieval_ports_are_current():
    """tests/golden/kmeans holds what ours_kmeans.py, philox.det_exp and soft_dtw_f32 compute now (the
    C++ tests CoreKMeans.* check core against the same file)."""
    from trajmicro_train import ours_kmeans
    assert ours_kmeans.main(["--check"]) == 0


@pytest.mark.skipif(not os.path.isdir(os.path.join(SHARED, "data", "eth-ucy", "eth", "train")), reason="no ETH data")
def test_the_expert_set_goldens_are_current():
    """tests/golden/uniedge-experts holds what expert_set gives now (the C++ reader is checked against it)."""
    from trajmicro_train import expert_goldens
    assert expert_goldens.main(["--check"]) == 0


def test_the_float32_retriever_finds_the_query_and_orders_clusters_by_size():
    from trajmicro_train.uniedge_goals import GoalRetriever, soft_dtw_f32
    rng = np.random.default_rng(3)
    experts = np.zeros((40, 20, 2))
    experts[:, 1:] = rng.normal(size=(40, 19, 2)) * 0.3
    experts = experts.astype(np.float32).astype(np.float64)
    retriever = GoalRetriever(experts, "deployable", "float32")
    near = retriever.nearest(retriever.features[7], count=10)
    assert near[0] == 7
    assert soft_dtw_f32(retriever.features[7], retriever.features[7:8], 2.0).dtype == np.float32
    centres, sizes = retriever.centres(near, 3, kmeans="ours")
    assert centres.shape == (3, 2) and sizes.sum() == 10 and list(sizes) == sorted(sizes, reverse=True)


def test_the_hodge_laguerre_goldens_are_current():
    """tests/golden/hodge-laguerre holds what laguerre_basis computes now (the C++ kernel is checked against it)."""
    from trajmicro_train import hodge_goldens
    assert hodge_goldens.main(["--check"]) == 0


def test_hodge_gcn_at_k_1_ignores_the_edge_graph_and_at_k_3_sums_three_terms():
    from trajmicro_train.uniedge import HodgeGCN, laguerre_basis
    torch.manual_seed(0)
    e = torch.randn(4, 128)
    graph = (torch.tensor([0, 1, 2, 3]), torch.tensor([1, 0, 3, 2]), torch.ones(4))
    one = HodgeGCN(1)
    assert torch.equal(one(e), one(e, graph))
    three = HodgeGCN(3)
    basis = laguerre_basis(e, graph, 3)
    want = three.lins[0](basis[0]) + three.lins[1](basis[1]) + three.lins[2](basis[2]) + three.bias
    assert torch.allclose(three(e, graph), want)
    assert torch.equal(basis[1], e - e[[1, 0, 3, 2]])

import os

import numpy as np
import pytest
import torch

from conftest import DATA, OFFICIAL_SDD
from trajmicro_train import data as tdata
from trajmicro_train.evaluate import agent_errors, evaluate, sample_futures, window_tensors
from trajmicro_train.model import SGCN, features_from_window, load_official, zero_softmax

have_official = pytest.mark.skipif(not os.path.isfile(OFFICIAL_SDD), reason="official checkpoint absent")
have_data = pytest.mark.skipif(not os.path.isdir(os.path.join(DATA, "sdd")), reason="benchmark data absent")

EXPECTED_UNUSED = [
    "sparse_weighted_adjacency_matrices.spatial_attention.embedding.bias",
    "sparse_weighted_adjacency_matrices.spatial_attention.embedding.weight",
    "sparse_weighted_adjacency_matrices.temporal_attention.embedding.bias",
    "sparse_weighted_adjacency_matrices.temporal_attention.embedding.weight",
]


def random_scene(n, class_features, seed=0):
    g = torch.Generator().manual_seed(seed)
    rel = torch.randn(n, 8, 2, generator=g) * 0.3
    rel[:, 0] = 0
    classes = torch.randint(0, 6, (n,), generator=g)
    return features_from_window(rel, classes, class_features)


@pytest.mark.parametrize("class_features,mask,params", [(True, "adaptive", 26457), (False, "fixed", 25369)])
def test_parameter_count_and_shapes(class_features, mask, params):
    model = SGCN(class_features, mask).eval()
    assert sum(p.numel() for p in model.parameters()) == params
    for n in (1, 2, 7):
        v = random_scene(n, class_features)
        assert v.shape == (8, n, 9 if class_features else 3)
        with torch.no_grad():
            assert model(v).shape == (12, n, 5)


@have_official
def test_official_checkpoint_maps_every_used_tensor():
    model = SGCN(True, "adaptive")
    state = torch.load(OFFICIAL_SDD, map_location="cpu")
    assert sum(t.numel() for t in state.values()) == 27673
    assert load_official(model, state) == EXPECTED_UNUSED
    for name, p in model.named_parameters():
        assert torch.isfinite(p).all(), name


@pytest.mark.parametrize("mask", ["fixed", "adaptive"])
def test_mask_and_adjacency_invariants(mask):
    torch.manual_seed(1)
    model = SGCN(True, mask).eval()
    inter = {}
    with torch.no_grad():
        model(random_scene(5, True), inter)
    for axis, size in (("spatial", 5), ("temporal", 8)):
        m, z = inter[f"mask_{axis}"], inter[f"adjacency_{axis}"]
        eye = torch.eye(size)
        off = m - eye
        # Off the identity, survivors keep their sigmoid value in (0, 1); the rest is exactly 0.
        assert ((off == 0) | ((off > 0) & (off < 1))).all()
        diag = torch.diagonal(m, dim1=-2, dim2=-1)
        assert ((diag == 1) | ((diag > 1) & (diag < 2))).all()
        # ZeroSoftmax keeps exact zeros where the mask is zero.
        assert (z[m == 0] == 0).all()
        assert (z.sum(-1) <= 1 + 1e-6).all()
        # Off the diagonal the mask is exactly the thresholded sigmoid.
        sig = torch.sigmoid(inter[f"mask_logits_{axis}"])
        threshold = sig.mean(dim=1, keepdim=True) if mask == "adaptive" else 0.5
        expected = torch.where(sig > threshold, sig, torch.zeros_like(sig))
        off_diagonal = ~eye.bool()
        assert torch.equal(m[..., off_diagonal], expected[..., off_diagonal])


def test_zero_softmax_reference_values():
    x = torch.tensor([[0.0, 1.0, -2.0]])
    y = zero_softmax(x)
    e = (np.exp([0.0, 1.0, -2.0]) - 1) ** 2
    np.testing.assert_allclose(y.numpy()[0], e / (e.sum() + 1e-5), rtol=1e-6)
    assert y[0, 0] == 0


def test_sampling_matches_head_covariance():
    head = torch.zeros(12, 1, 5)
    head[..., 2] = np.log(0.5)
    head[..., 3] = np.log(0.25)
    head[..., 4] = 0.5
    g = torch.Generator().manual_seed(0)
    pos = sample_futures(head, torch.zeros(1, 2), 20000, g)
    d = pos[:, 0, 0].numpy()
    cov = np.cov(d.T)
    rho = np.tanh(0.5)
    np.testing.assert_allclose(cov, [[0.25, rho * 0.125], [rho * 0.125, 0.0625]], atol=0.01)


def test_agent_errors_take_minima_separately():
    truth = np.zeros((12, 1, 2))
    pred = np.zeros((2, 12, 1, 2))
    pred[0, :, 0, 1] = 1.0          # ADE 1, FDE 1
    pred[1, -1, 0, 0] = 6.0         # ADE 0.5, FDE 6
    best_ade, best_fde, mean_ade, mean_fde = agent_errors(pred, truth, 10.0)
    assert best_ade[0] == pytest.approx(5.0) and best_fde[0] == pytest.approx(10.0)
    assert mean_ade[0] == pytest.approx(7.5) and mean_fde[0] == pytest.approx(35.0)


@have_official
@have_data
def test_official_model_on_sdd_subset_is_in_the_published_range():
    """A fast smoke check (first 300 test windows); the full evaluation is in docs/results.md."""
    model = SGCN(True, "adaptive")
    load_official(model, torch.load(OFFICIAL_SDD, map_location="cpu"))
    windows = tdata.load_split(os.path.join(DATA, "sdd", "test"))[:300]
    m = evaluate(model, windows, seed=0, scale=10.0)
    assert m["agents"] == sum(w.num_agents for w in windows)
    # Deterministic part: the mean trajectory depends on the weights only.
    m2 = evaluate(model, windows, seed=1, scale=10.0)
    assert m["mean_traj.ade"] == m2["mean_traj.ade"]
    assert m["best_of_k.ade"] < m["mean_of_k.ade"] < 3 * m["best_of_k.ade"]
    assert 3.0 < m["best_of_k.ade"] < 30.0


@pytest.mark.parametrize("class_features,mask", [(True, "adaptive"), (False, "fixed")])
def test_batched_forward_equals_scene_by_scene(class_features, mask):
    torch.manual_seed(3)
    model = SGCN(class_features, mask).eval()
    scenes = [random_scene(6, class_features, seed=s) for s in range(3)]
    with torch.no_grad():
        batched = model(torch.stack(scenes))
        for i, v in enumerate(scenes):
            torch.testing.assert_close(batched[i], model(v), rtol=1e-6, atol=1e-7)

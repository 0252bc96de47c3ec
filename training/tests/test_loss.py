import math

import torch

from trajmicro_train.train import NLL_CAP, NLL_FORM, OLD_NLL_FORM, bivariate_nll, nll_history


def naive_nll(head, target):
    """The textbook float form: sigma = exp(log sigma), rho = tanh, log(1 - rho^2)."""
    dx = target[..., 0] - head[..., 0]
    dy = target[..., 1] - head[..., 1]
    sx, sy = torch.exp(head[..., 2]), torch.exp(head[..., 3])
    rho = torch.tanh(head[..., 4])
    one_minus = 1.0 - rho * rho
    z = (dx / sx) ** 2 + (dy / sy) ** 2 - 2.0 * rho * dx * dy / (sx * sy)
    nll = math.log(2.0 * math.pi) + head[..., 2] + head[..., 3] + 0.5 * torch.log(one_minus) + z / (2.0 * one_minus)
    return torch.clamp(nll, max=NLL_CAP).mean(dim=(1, 2))


def test_equals_textbook_form_on_ordinary_heads():
    g = torch.Generator().manual_seed(0)
    head = torch.randn(3, 12, 5, 5, generator=g, dtype=torch.float64)
    target = torch.randn(3, 12, 5, 2, generator=g, dtype=torch.float64)
    ours = bivariate_nll(head.float(), target.float()).double()
    ref = naive_nll(head, target)
    assert torch.allclose(ours, ref, rtol=1e-6, atol=1e-6), (ours, ref)


def test_finite_loss_and_gradient_at_extreme_heads():
    # Huge and tiny sigmas, rho saturated to +-1 in float: the float form's backward gives NaN here.
    head = torch.tensor([[[[0.0, 0.0, 100.0, 0.0, 0.0]], [[0.0, 0.0, -60.0, -60.0, 0.0]],
                          [[1.0, 1.0, 0.0, 0.0, 40.0]], [[1.0, -1.0, 0.0, 0.0, -400.0]]]])
    target = torch.tensor([[[[5.0, 3.0]], [[0.0, 0.0]], [[0.5, 0.5]], [[0.0, 0.0]]]])
    for loss_fn, expect_finite in ((bivariate_nll, True), (naive_nll, False)):
        h = head.clone().requires_grad_(True)
        loss = loss_fn(h, target).sum()
        loss.backward()
        finite = bool(torch.isfinite(loss)) and bool(torch.isfinite(h.grad).all())
        assert finite == expect_finite, loss_fn.__name__


def test_nll_form_of_resumed_runs():
    assert nll_history(NLL_FORM, 10, 150) == NLL_FORM
    assert nll_history(OLD_NLL_FORM, 150, 150) == OLD_NLL_FORM  # finished before the change
    mixed = nll_history(OLD_NLL_FORM, 40, 150)
    assert mixed == f"{OLD_NLL_FORM} to epoch 39, then {NLL_FORM}"
    assert nll_history(mixed, 90, 150) == mixed  # resuming again adds nothing

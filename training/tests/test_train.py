import hashlib
import json
import math
import os

import pytest
import torch

from conftest import SYNTHETIC
from trajmicro_train import evaluate as tevaluate
from trajmicro_train import export as texport
from trajmicro_train import safetensors_io
from trajmicro_train import train as ttrain


def test_nll_matches_density_and_caps_like_the_released_loss():
    head = torch.zeros(1, 12, 2, 5)
    head[..., 2] = math.log(0.5)
    head[..., 4] = 0.3
    target = torch.full((1, 12, 2, 2), 0.2)
    sx, sy, rho = 0.5, 1.0, math.tanh(0.3)
    z = (0.2 / sx) ** 2 + 0.2 ** 2 - 2 * rho * 0.2 * 0.2 / (sx * sy)
    density = math.exp(-z / (2 * (1 - rho ** 2))) / (2 * math.pi * sx * sy * math.sqrt(1 - rho ** 2))
    assert ttrain.bivariate_nll(head, target).item() == pytest.approx(-math.log(density), rel=1e-5)
    far = torch.full((1, 12, 2, 2), 1e3)
    assert ttrain.bivariate_nll(head, far).item() == pytest.approx(ttrain.NLL_CAP)


def test_two_epochs_then_resume(tmp_path):
    # The synthetic set has train/ and test/; use test/ as val/ for this smoke run.
    split = tmp_path / "split"
    split.mkdir()
    os.symlink(os.path.join(SYNTHETIC, "train"), split / "train")
    os.symlink(os.path.join(SYNTHETIC, "test"), split / "val")
    out = tmp_path / "run"
    args = ["--model", "sgcn", "--data", str(split), "--out", str(out), "--batch-windows", "16"]
    assert ttrain.main(args + ["--epochs", "1"]) == 0
    assert ttrain.main(args + ["--epochs", "2"]) == 0  # resumes at epoch 1
    history = json.loads((out / "history.json").read_text())
    assert [h["epoch"] for h in history["history"]] == [0, 1]
    assert all(math.isfinite(h["train_loss"]) and math.isfinite(h["val_loss"]) for h in history["history"])
    assert (out / "best.pt").exists()
    assert json.loads((out / "config.json").read_text())["nll"] == ttrain.NLL_FORM

    # Export the run: weights, spec and a manifest line that names the sha256 of the weights.
    weights = tmp_path / "weights"
    weights.mkdir()
    (weights / "MANIFEST.md").write_text("| file | model |\n(none yet)\n")
    split_test = tmp_path / "split_test"
    split_test.mkdir()
    os.symlink(os.path.join(SYNTHETIC, "test"), split_test / "test")
    os.symlink(os.path.join(SYNTHETIC, "train"), split_test / "val")
    assert texport.main(["--run", str(out), "--data", str(split_test), "--name", "sgcn_synth", "--seeds", "2",
                         "--weights-dir", str(weights)]) == 0
    tensors, meta = safetensors_io.load(str(weights / "sgcn_synth.safetensors"))
    spec = json.loads((weights / "sgcn_synth.json").read_text())
    assert spec["model"] == "sgcn" and spec["config"]["mask"] == "fixed"
    assert sorted(spec["tensors"]) == sorted(tensors)
    digest = hashlib.sha256((weights / "sgcn_synth.safetensors").read_bytes()).hexdigest()
    manifest = (weights / "MANIFEST.md").read_text()
    assert digest == spec["sha256"] and digest in manifest and "(none yet)" not in manifest
    assert "test minADE/minFDE" in manifest and "val minADE/minFDE" in manifest

    # The evaluation command reads the same run (its best.pt) directly.
    assert tevaluate.main(["--run", str(out), "--data", str(split_test), "--seeds", "1", "--json"]) == 0


def test_uniedge_training_recovers_from_the_loss_cap(tmp_path, monkeypatch):
    """An epoch whose validation loss sits at the NLL cap (no gradient left) reloads best.pt, clears
    the momentum and halves the learning rate; the resumed run trains on from there."""
    from trajmicro_train import train_uniedge
    split = tmp_path / "split"
    split.mkdir()
    os.symlink(os.path.join(SYNTHETIC, "train"), split / "train")
    os.symlink(os.path.join(SYNTHETIC, "test"), split / "val")
    out = tmp_path / "run"
    args = ["--data", str(split), "--out", str(out), "--max-steps", "1", "--batch-windows", "4"]
    losses = iter([1.0, ttrain.NLL_CAP, 0.5])
    monkeypatch.setattr(train_uniedge, "validation_loss", lambda *unused: next(losses))
    assert train_uniedge.main(args + ["--epochs", "2"]) == 0
    last = torch.load(out / "last.pt")
    best = torch.load(out / "best.pt")
    assert [h["recovered"] for h in last["history"]] == [False, True]
    assert last["history"][1]["lr"] == pytest.approx(0.005)
    assert last["best"]["epoch"] == 0
    assert all(torch.equal(last["model"][k], best[k]) for k in best)  # epoch 0's weights again
    assert not last["optimizer"]["state"]  # no momentum carried over
    assert train_uniedge.main(args + ["--epochs", "3"]) == 0  # resumes at epoch 2
    history = json.loads((out / "history.json").read_text())
    assert [h["recovered"] for h in history["history"]] == [False, True, False]
    assert history["history"][2]["lr"] == pytest.approx(0.005) and history["best"]["epoch"] == 2

import json
import os
import shutil
import subprocess

import numpy as np
import pytest
import torch

from trajmicro_train import export_onnx, timing

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
ORT_MODULES = os.path.join(ROOT, "build", "onnxruntime", "node_modules")
HAVE_ORT = shutil.which("node") is not None and os.path.isdir(os.path.join(ORT_MODULES, "onnxruntime-node"))


def saved_inputs(directory, entry):
    return [torch.from_numpy(np.fromfile(directory / i["file"], dtype="<f4").reshape(i["shape"]))
            for i in entry["inputs"]]


def test_export_writes_the_scene_and_pytorchs_output_beside_each_file(tmp_path):
    manifest = export_onnx.export(str(tmp_path), [2])
    mcsgcn, uniedge = manifest["entries"]
    assert (mcsgcn["model"], uniedge["model"]) == ("mcsgcn", "uniedge") and manifest["opset"] == 17
    for entry, model, scene in ((mcsgcn, export_onnx.mcsgcn_model()[0], (timing.scene(2),)),
                                (uniedge, export_onnx.uniedge_model()[0], timing.uniedge_scene(2))):
        assert entry["agents"] == 2 and (tmp_path / entry["onnx"]).stat().st_size > 10_000
        inputs = saved_inputs(tmp_path, entry)
        for saved, expected in zip(inputs, scene):
            np.testing.assert_array_equal(saved.numpy(), expected.numpy())
        with torch.no_grad():
            expected = model(*inputs).numpy()
        saved = np.fromfile(tmp_path / entry["torch_output"], dtype="<f4").reshape(entry["output_shape"])
        np.testing.assert_array_equal(saved, expected)  # the unmodified reference's output
    assert json.loads((tmp_path / "manifest.json").read_text()) == manifest


@pytest.mark.parametrize("n", [3, 16])
def test_the_exported_uniedge_computes_the_reference_function(n):
    reference, _ = export_onnx.uniedge_model()
    rewritten = export_onnx.uniedge_exportable(export_onnx.uniedge_model()[0])
    scene = timing.uniedge_scene(n)
    with torch.no_grad():
        expected, got = reference(*scene), rewritten(*scene)
    assert not torch.equal(got, expected)  # rounded differently ...
    np.testing.assert_allclose(got.numpy(), expected.numpy(), rtol=0, atol=1e-5)  # ... the same function


@pytest.mark.skipif(not HAVE_ORT, reason="Node.js or onnxruntime-node (scripts/onnxruntime-timing.sh installs it) is missing")
@pytest.mark.parametrize("model", export_onnx.MODELS)
def test_onnxruntime_reproduces_pytorch_and_the_check_can_fail(tmp_path, model):
    export_onnx.export(str(tmp_path), [2], [model])
    script = os.path.join(ROOT, "scripts", "onnxruntime-timing.js")
    env = dict(os.environ, NODE_PATH=ORT_MODULES)
    run = subprocess.run(["node", script, str(tmp_path), "3"], env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    (result,) = json.loads(run.stdout)["results"]
    assert result["model"] == model and result["matches_torch"] and result["max_abs_difference_to_torch"] < 1e-4
    strict = subprocess.run(["node", script, str(tmp_path), "3", "0"], env=env, capture_output=True, text=True)
    assert strict.returncode == 1  # float32 ORT and PyTorch differ in the last bits: a zero tolerance fails

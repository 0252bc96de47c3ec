import json

from trajmicro_train import timing


def test_timing_reports_every_agent_count(capsys):
    assert timing.main(["--repeats", "2", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    counts = [r["agents"] for r in info["results"] if r["threads"] == 1]
    assert counts == list(timing.AGENT_COUNTS)
    assert all(r["median_ms"] > 0 for r in info["results"])


def test_uniedge_timing_runs_the_official_forward(capsys):
    assert timing.main(["--model", "uniedge", "--repeats", "2", "--one-thread", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["model"] == "uniedge" and [r["agents"] for r in info["results"]] == list(timing.AGENT_COUNTS)
    assert "blas" in info["blas"] or info["blas"] in ("none mapped", "unknown")

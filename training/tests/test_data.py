"""The Python windows must be the C++ windows: same counts, same content, same order."""
import json
import os
import subprocess

import numpy as np
import pytest

from conftest import CLI, DATA, SYNTHETIC
from trajmicro_train import data as tdata

have_data = pytest.mark.skipif(not os.path.isdir(os.path.join(DATA, "sdd")), reason="benchmark data absent")
have_cli = pytest.mark.skipif(not os.access(CLI, os.X_OK), reason="C++ CLI not built (build/release)")


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_synthetic_counts_match_construction():
    windows = tdata.load_split(os.path.join(SYNTHETIC, "test"))
    assert tdata.count(windows) == (21, 91)
    assert [w.num_agents for w in windows[:11]] == [4] * 10 + [5]


def test_gap_and_duplicate_agents_are_dropped(tmp_path):
    lines = []
    for f in range(20):
        for a in (1, 2, 3):
            if a == 2 and f == 7:
                continue  # gap
            lines.append(f"{f}\t{a}\t1.0\t2.0")
    lines.append("5\t3\t9.0\t9.0")  # agent 3: two rows in frame 5
    lines.append("6\t4\t1.0")        # malformed: dropped and reported
    tmp = tmp_path / "split"
    tmp.mkdir()
    write(tmp, "a.txt", "\n".join(lines) + "\n")
    diagnostics = []
    windows = tdata.load_split(str(tmp), diagnostics=diagnostics)
    assert windows == []  # only agent 1 survives: a window needs two
    assert len(diagnostics) == 1 and diagnostics[0].line == len(lines)


def test_rounding_scaling_and_class_from_first_row(tmp_path):
    tmp = tmp_path / "sdd"
    tmp.mkdir()
    lines = []
    for f in range(20):
        lines.append(f"{f} 7 1.00015 -2.00005 {'Biker' if f == 0 else 'Car'}")
        lines.append(f"{f} 3 5 5 Pedestrian")
    write(tmp, "s.txt", "\n".join(lines) + "\n")
    (w,) = tdata.load_split(str(tmp))
    assert list(w.agent_ids) == [3, 7]
    assert list(w.class_ids) == [tdata.SDD_CLASSES.index("Pedestrian"), tdata.SDD_CLASSES.index("Biker")]
    assert w.positions[1, 0, 0] == 1.0002 / 10 and w.positions[1, 0, 1] == -2.0 / 10


@have_data
@pytest.mark.parametrize("split,windows,agents", [
    ("eth", 70, 181), ("hotel", 301, 1053), ("univ", 947, 24334), ("zara1", 602, 2253), ("zara2", 921, 5833)])
def test_eth_ucy_test_counts(split, windows, agents):
    assert tdata.count(tdata.load_split(os.path.join(DATA, "eth-ucy", split, "test"))) == (windows, agents)


@have_data
def test_sdd_test_counts():
    windows = tdata.load_split(os.path.join(DATA, "sdd", "test"))
    assert tdata.count(windows) == (9435, 61205)
    assert max(w.num_agents for w in windows) == 26


@have_data
@have_cli
@pytest.mark.parametrize("dataset", ["eth-ucy", "sdd"])
def test_counts_agree_with_cpp_for_every_part(dataset):
    out = json.loads(subprocess.run([CLI, "windows", "--data", os.path.join(DATA, dataset), "--json"],
                                    check=True, capture_output=True, text=True).stdout)
    for split, parts in out.items():
        folder = os.path.join(DATA, dataset) if dataset == "sdd" else os.path.join(DATA, dataset, split)
        for part, stats in parts.items():
            windows = tdata.load_split(os.path.join(folder, part))
            assert tdata.count(windows) == (stats["windows"], stats["agents"]), (split, part)


@have_data
@have_cli
def test_window_content_agrees_with_cpp():
    folder = os.path.join(DATA, "sdd", "test")
    windows = tdata.load_split(folder)
    for index in (0, 1234, len(windows) - 1):
        out = json.loads(subprocess.run([CLI, "windows", "--data", os.path.join(DATA, "sdd"), "--dump", str(index)],
                                        check=True, capture_output=True, text=True).stdout)
        w = windows[index]
        assert out["file"] == w.file and out["start_index"] == w.start_index
        assert out["agent_ids"] == [int(a) for a in w.agent_ids]
        assert out["class_ids"] == [int(c) for c in w.class_ids]
        np.testing.assert_array_equal(np.array(out["positions"]), w.positions)

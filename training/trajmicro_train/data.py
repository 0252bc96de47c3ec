"""Benchmark readers and scene windows, identical to the C++ host readers (core/host).

Windows follow the field's standard loader (docs/models.md "Data"): unique frame
ids sorted ascending; for each start s the 20 consecutive unique frames s..s+19; an agent is kept
only with exactly one row in each of them; a window needs more than one kept agent; agents by
ascending id; coordinates rounded to 4 decimals (numpy's round-half-even of x * 1e4), then divided
by the coordinate divisor (10 for SDD); displacements computed in float64 from the rounded,
scaled positions and cast to float32 afterwards, as the released loaders do. Files are taken in
name order.
"""
from __future__ import annotations

import dataclasses
import os
from typing import Iterable, List, Optional

import numpy as np

OBS_LEN = 8
PRED_LEN = 12
SEQ_LEN = OBS_LEN + PRED_LEN

# One-hot class order of the published Multiclass-SGCN checkpoint (index 0..5).
SDD_CLASSES = ("Cart", "Skater", "Bus", "Car", "Pedestrian", "Biker")
NO_CLASS = -1


@dataclasses.dataclass
class Window:
    file: str
    start_index: int
    start_frame: float
    agent_ids: np.ndarray  # (N,) int64
    class_ids: np.ndarray  # (N,) int8, NO_CLASS for ETH/UCY
    positions: np.ndarray  # (N, 20, 2) float64, rounded and scaled

    @property
    def num_agents(self) -> int:
        return int(self.agent_ids.shape[0])

    def displacements(self) -> np.ndarray:
        """(N, 20, 2) float64: p_t - p_{t-1}, zero at t = 0."""
        rel = np.zeros_like(self.positions)
        rel[:, 1:] = self.positions[:, 1:] - self.positions[:, :-1]
        return rel


@dataclasses.dataclass
class Diagnostic:
    file: str
    line: int
    message: str


def _parse_lines(path: str, sdd: bool, diagnostics: List[Diagnostic]) -> np.ndarray:
    """Rows (frame, agent, x, y, class) as float64; malformed lines are reported and skipped."""
    rows = []
    delimiter = " " if sdd else "\t"
    columns = 5 if sdd else 4
    name = os.path.basename(path)
    with open(path, "r", encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, start=1):
            line = line.strip()
            if not line:
                continue
            fields = line.split(delimiter)
            if len(fields) != columns:
                diagnostics.append(Diagnostic(name, number, f"expected {columns} columns, found {len(fields)}"))
                continue
            try:
                values = [float(v) for v in fields[:4]]
            except ValueError:
                diagnostics.append(Diagnostic(name, number, "non-numeric field"))
                continue
            if not all(np.isfinite(values)) or values[0] != round(values[0]) or values[1] != round(values[1]):
                diagnostics.append(Diagnostic(name, number, "non-finite value or non-integral frame/agent id"))
                continue
            cls = NO_CLASS
            if sdd:
                if fields[4] not in SDD_CLASSES:
                    diagnostics.append(Diagnostic(name, number, f"unknown SDD class '{fields[4]}'"))
                    continue
                cls = SDD_CLASSES.index(fields[4])
            rows.append(values + [cls])
    return np.asarray(rows, dtype=np.float64).reshape(-1, 5)


def build_windows(rows: np.ndarray, file: str, divisor: float = 1.0, min_agents: int = 2) -> List[Window]:
    windows: List[Window] = []
    if rows.shape[0] == 0:
        return windows
    frames = np.unique(rows[:, 0])
    frame_index = np.searchsorted(frames, rows[:, 0])
    order = np.lexsort((np.arange(rows.shape[0]), frame_index))  # by frame, then file order
    rows, frame_index = rows[order], frame_index[order]
    starts = np.searchsorted(frame_index, np.arange(frames.shape[0] + 1))
    for s in range(0, frames.shape[0] - SEQ_LEN + 1):
        chunk = rows[starts[s]:starts[s + SEQ_LEN]]
        steps = frame_index[starts[s]:starts[s + SEQ_LEN]] - s
        kept = []
        for agent in np.unique(chunk[:, 1]):
            sel = chunk[:, 1] == agent
            agent_steps = steps[sel]
            if agent_steps.shape[0] == SEQ_LEN and np.array_equal(agent_steps, np.arange(SEQ_LEN)):
                kept.append((agent, chunk[sel]))
        if len(kept) < min_agents:
            continue
        positions = np.stack([np.round(r[:, 2:4], 4) / divisor for _, r in kept])
        windows.append(Window(
            file=file,
            start_index=s,
            start_frame=float(frames[s]),
            agent_ids=np.array([int(a) for a, _ in kept], dtype=np.int64),
            class_ids=np.array([int(r[0, 4]) for _, r in kept], dtype=np.int8),
            positions=positions,
        ))
    return windows


def load_split(directory: str, sdd: Optional[bool] = None, divisor: Optional[float] = None,
               diagnostics: Optional[List[Diagnostic]] = None, min_agents: int = 2) -> List[Window]:
    """All windows of the *.txt files of `directory`, files in name order.

    min_agents: 2 is the standard loader's rule; UniEdge's released training loader keeps windows
    with a single agent too (1).

    sdd: None sniffs the format from the first line (a tab means ETH/UCY). divisor: None means 10
    for SDD (the published protocol) and 1 for ETH/UCY.
    """
    files = sorted(f for f in os.listdir(directory) if f.endswith(".txt"))
    if not files:
        raise FileNotFoundError(f"{directory}: no .txt track files")
    if sdd is None:
        with open(os.path.join(directory, files[0])) as f:
            sdd = "\t" not in f.readline()
    if divisor is None:
        divisor = 10.0 if sdd else 1.0
    diagnostics = [] if diagnostics is None else diagnostics
    windows: List[Window] = []
    for name in files:
        rows = _parse_lines(os.path.join(directory, name), sdd, diagnostics)
        windows.extend(build_windows(rows, name, divisor, min_agents))
    return windows


def count(windows: Iterable[Window]):
    windows = list(windows)
    return len(windows), sum(w.num_agents for w in windows)

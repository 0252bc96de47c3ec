"""UniEdge's goal retrieval, as released (docs/models.md "Goal retrieval as released").

This module holds the expert set so far: every 20-step trajectory of a split's training files, in
the 24 rotations the released training loader makes.
  - Each file's (x, y) are turned about the world origin by 0, 15, ..., 345 degrees.
  - Only then are they rounded to 4 decimals.
  - Windows are 20 consecutive unique frames, and an agent counts when its first and last rows in
    the window are 20 frames apart.
  - Windows with a single agent count too: the training loader keeps every window with at least
    one agent, unlike the standard test loader's two.
The files are taken in name order (the released loader uses directory order).
"""
from __future__ import annotations

import os
from typing import List

import numpy as np

SEQ_LEN = 20
ROTATIONS_DEG = tuple(range(0, 360, 15))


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
            chunks.append(rel)
    return np.concatenate(chunks, axis=0)

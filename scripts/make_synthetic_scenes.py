#!/usr/bin/env python3
"""Writes the small synthetic ETH/UCY-format scene set that the project ships (tests/data/synthetic).

It stands in for the benchmark data where ../shared/data is absent: the main job evaluates the
baseline on it, and the tests count its windows. Deterministic (no RNG): re-running it reproduces
the committed files byte for byte.

test/crossing.txt: frames 0..390 (40 unique frames, step 10); agents 1-4 span all 40 frames
(1 and 2 walk opposite ways, 3 curves, 4 stands still), agent 5 only frames 100..350 (26 frames).
-> 21 windows (starts 0..20), agent 5 in the 7 windows starting at frame index 10..16: 91 agents.
train/walkers.txt: 6 agents of the same kinds of motion (3 straight lines, 3 gentle arcs), 60 frames.
"""
import math
import os
import sys


def fmt(v):
    return f"{v:.2f}"


def write(path, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    rows.sort(key=lambda r: (r[0], r[1]))
    with open(path, "w") as f:
        for frame, agent, x, y in rows:
            f.write(f"{frame:.1f}\t{agent:.1f}\t{fmt(x)}\t{fmt(y)}\n")


def crossing():
    rows = []
    for k in range(40):
        frame = 10 * k
        rows.append((frame, 1, -8.0 + 0.48 * k, 1.0))
        rows.append((frame, 2, 9.0 - 0.40 * k, -0.5 + 0.01 * k))
        a = 0.04 * k
        rows.append((frame, 3, 5.0 * math.cos(a), 5.0 * math.sin(a) - 3.0))
        rows.append((frame, 4, 2.0, 2.0))
        if 10 <= k <= 35:
            rows.append((frame, 5, 0.3 * (k - 10), 4.0 - 0.2 * (k - 10)))
    return rows


def walkers():
    rows = []
    for k in range(60):
        frame = 10 * k
        for agent in range(1, 4):
            rows.append((frame, agent, -10.0 + (0.3 + 0.1 * agent) * k, 3.0 * agent - 0.02 * agent * k))
        for agent in range(4, 7):
            r = 2.0 * agent
            a = (0.4 / r) * k + agent
            rows.append((frame, agent, r * math.cos(a), r * math.sin(a)))
    return rows


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "tests", "data", "synthetic")
    write(os.path.join(root, "test", "crossing.txt"), crossing())
    write(os.path.join(root, "train", "walkers.txt"), walkers())


if __name__ == "__main__":
    main()

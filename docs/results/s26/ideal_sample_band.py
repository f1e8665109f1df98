#!/usr/bin/env python3
"""Session 26, "Measuring the wheels" (docs/RESULTS.md): what a perfect shape at the node's
density would score on eval's low-band columns. For each test view whose input covers at least
15% of the truth's lowest band (low_recall_input >= 0.15 in ROWS, an eval objects.csv made with
--complete-surface visible), a random 2,048-point subset of the visible-surface truth stands in
for the completion: its recall, low_recall, kept and low_kept (definitions: docs/LOSSES.md),
tau = 0.01, band 0.1, as the evaluator. Usage (repository root):
  python3 docs/results/s26/ideal_sample_band.py docs/results/s26/rows/alltest_visible_shipped.csv
"""
import csv
import os
import random
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../scripts"))
from nearest_training_car import read_pcd  # noqa: E402

TAU, BAND, POINTS, DATA = 0.01, 0.1, 2048, "data/cars/test"


def cell(p):
    return (int(p[0] // TAU), int(p[1] // TAU), int(p[2] // TAU))


def covered(cloud, truth):
    """Per truth point: a cloud point within TAU (a hash grid of TAU cells)."""
    grid = {}
    for q in cloud:
        grid.setdefault(cell(q), []).append(q)
    def hit(p):
        c = cell(p)
        return any(sum((a - b) ** 2 for a, b in zip(p, q)) < TAU * TAU
                   for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)
                   for q in grid.get((c[0] + dx, c[1] + dy, c[2] + dz), ()))
    return [hit(p) for p in truth]


def kept(shown, drawn, mask):
    seen = [i for i, s in enumerate(shown) if s and mask[i]]
    return sum(drawn[i] for i in seen) / len(seen) if seen else float("nan")


def main():
    rows = [r for r in csv.DictReader(open(sys.argv[1])) if float(r["low_recall_input"]) >= 0.15]
    out = []
    for r in rows:
        mesh, view = r["name"].split("/")
        truth = read_pcd(f"{DATA}/visible_complete/{mesh}.pcd")
        partial = read_pcd(f"{DATA}/partial/{mesh}/{int(view):03d}.pcd")
        sample = random.Random(int(view)).sample(truth, POINTS)
        top = min(p[1] for p in truth) + BAND
        low = [p[1] <= top for p in truth]
        shown, drawn = covered(partial, truth), covered(sample, truth)
        out.append((sum(drawn) / len(truth),
                    sum(d for d, l in zip(drawn, low) if l) / sum(low),
                    kept(shown, drawn, [True] * len(truth)), kept(shown, drawn, low)))
    names = ["recall", "low_recall", "kept", "low_kept"]
    print(f"{len(out)} views, a random {POINTS}-point subset of the truth:",
          ", ".join(f"{n} {statistics.mean(o[k] for o in out):.3f}" for k, n in enumerate(names)))


if __name__ == "__main__":
    main()

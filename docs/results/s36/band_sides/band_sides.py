#!/usr/bin/env python3
"""Session 36: where in the wheels' band a completion misses, by side. For the dense views of an
eval's objects.csv (low_recall_input >= 0.15), completes each view with MODEL as the node
publishes (surface projection 0.05) and splits the output's points in the truth's low band
(canonical y <= the truth's lowest + 0.1, core/metrics.h lowBandTop) by side of the car's plane
of symmetry (the seen side: the side of the input's mean z). Per side: the band's points and
their precision (the share within tau = 0.01 of the visible-surface truth, as the evaluator's
low_precision). The evaluator's own low_precision is printed beside as a check. Where the
misses are along the car: the band's points and its misses (both sides) in ten bins of canonical
x from -0.5 (the rear) to 0.5, and in three bins of height above the truth's lowest point.

Usage: band_sides.py MODEL OBJECTS.csv [--data data/cars] [--split test] > rows.csv"""
import argparse
import csv
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "..",
                                "scripts"))
from nearest_training_car import read_pcd  # noqa: E402
from side_view_picture import complete  # noqa: E402

TAU = 0.01
BAND = 0.1


def grid(points):
    cells = {}
    for p in points:
        cells.setdefault(tuple(int(c // TAU) for c in p), []).append(p)
    return cells


def near(cells, q):
    cx, cy, cz = (int(c // TAU) for c in q)
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                for p in cells.get((cx + dx, cy + dy, cz + dz), ()):
                    if sum((a - b) ** 2 for a, b in zip(p, q)) < TAU * TAU:
                        return True
    return False


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("model")
    ap.add_argument("objects")
    ap.add_argument("--data", default="data/cars")
    ap.add_argument("--split", default="test")
    a = ap.parse_args()
    rows = [r for r in csv.DictReader(open(a.objects))
            if r["low_recall_input"] and float(r["low_recall_input"]) >= 0.15]
    out = csv.writer(sys.stdout)
    out.writerow(["name", "eval_low_precision", "band_points", "seen_points", "seen_precision",
                  "unseen_points", "unseen_precision", "x_points", "x_misses", "y_points",
                  "y_misses"])
    with tempfile.TemporaryDirectory() as tmp:
        for r in rows:
            mesh, view = r["name"].split("/")
            partial = read_pcd(os.path.join(a.data, a.split, "partial", mesh, f"{int(view):03d}.pcd"))
            truth = read_pcd(os.path.join(a.data, a.split, "visible_complete", f"{mesh}.pcd"))
            box = read_pcd(os.path.join(a.data, a.split, "complete", f"{mesh}.pcd"))
            output = complete(a.model, partial, box, 0.05, tmp)
            top = min(p[1] for p in truth) + BAND
            cells = grid(truth)
            seen_sign = 1 if sum(p[2] for p in partial) > 0 else -1
            sides = {True: [0, 0], False: [0, 0]}  # seen?: [points, within tau]
            xs, xm, ys, ym = [0] * 10, [0] * 10, [0] * 3, [0] * 3
            for q in output:
                if q[1] <= top:
                    s = sides[(q[2] > 0) == (seen_sign > 0)]
                    hit = near(cells, q)
                    s[0] += 1
                    s[1] += hit
                    xb = min(9, max(0, int((q[0] + 0.5) * 10)))
                    yb = min(2, max(0, int((q[1] - (top - BAND)) / BAND * 3)))
                    xs[xb] += 1
                    xm[xb] += not hit
                    ys[yb] += 1
                    ym[yb] += not hit
            share = lambda s: f"{s[1] / s[0]:.4f}" if s[0] else ""
            out.writerow([r["name"], r["low_precision"], sides[True][0] + sides[False][0],
                          sides[True][0], share(sides[True]), sides[False][0], share(sides[False]),
                          ";".join(map(str, xs)), ";".join(map(str, xm)), ";".join(map(str, ys)),
                          ";".join(map(str, ym))])
            sys.stdout.flush()


if __name__ == "__main__":
    main()

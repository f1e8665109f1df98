#!/usr/bin/env python3
"""Session 26, "Measuring the wheels" (docs/RESULTS.md): temporary diagnostics of the low band on
the dense test views (those whose input covers >= 15% of the truth's lowest band in ROWS, an
eval objects.csv made with --complete-surface visible), with the shipped model through the tool's
`complete` (projected, radius 0.05). Records of what was measured, not tools.

  where                       where the output's band points lie (near / far side / under the
                              body; within 0.02 of the input or not) and how many miss the truth
  beams ANGLE MARGIN          move an output point with a measured return farther along its
                              beam from the sensor onto that return (free-space carving)
  holes R_HOLE RADIUS COUNT   move a band point over R_HOLE from the input with >= COUNT input
                              points within RADIUS onto its nearest input point

Usage (repository root, built tool): python3 docs/results/s26/band_diagnostics.py MODE [ARGS]
  (session 26: where; beams 0.004 0.03; holes 0.02 0.05 8), 12 random dense views (seed 0).
"""
import csv
import math
import os
import random
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "../../../scripts"))
from nearest_training_car import read_pcd  # noqa: E402
from side_view_picture import complete  # noqa: E402

TAU, BAND, VIEWS = 0.01, 0.1, 12
DATA, ROWS, MODEL = "data/cars/test", "docs/results/s26/rows/alltest_visible_shipped.csv", "models/online_landau.pt"


def grid(cloud, cell):
    g = {}
    for p in cloud:
        g.setdefault(tuple(int(v // cell) for v in p), []).append(p)
    return g, cell


def within(g, p, r):
    cells, cell = g
    k, n = tuple(int(v // cell) for v in p), int(math.ceil(r / cell))
    return [q for dx in range(-n, n + 1) for dy in range(-n, n + 1) for dz in range(-n, n + 1)
            for q in cells.get((k[0] + dx, k[1] + dy, k[2] + dz), ()) if math.dist(p, q) < r]


def sensor_in_canonical(corners):
    """The sensor (origin of the box's frame) in the box's canonical frame (core/canonical_frame.h)."""
    c = [(min(b[i] for b in corners) + max(b[i] for b in corners)) / 2 for i in range(3)]
    yaw = math.atan2(corners[3][1] - corners[0][1], corners[3][0] - corners[0][0])
    co, si = math.cos(-yaw), math.sin(-yaw)
    def rot(p):
        q = [p[i] - c[i] for i in range(3)]
        return [co * q[0] - si * q[1], si * q[0] + co * q[1], q[2]]
    s = rot(corners[3])[0] - rot(corners[0])[0]
    o = [v / s for v in rot([0, 0, 0])]
    return o[0], o[2], o[1]


def beams(out, partial, sensor, angle, margin):
    def ray(p):
        v = [p[i] - sensor[i] for i in range(3)]
        r = math.sqrt(sum(x * x for x in v))
        return r, [x / r for x in v]
    returns = {}
    for q in partial:
        r, u = ray(q)
        returns.setdefault(tuple(int(x // angle) for x in u), []).append((u, r, q))
    moved = []
    for p in out:
        r, u = ray(p)
        k = tuple(int(x // angle) for x in u)
        behind = [(rq, q) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)
                  for (w, rq, q) in returns.get((k[0] + dx, k[1] + dy, k[2] + dz), ())
                  if math.dist(u, w) < angle and rq > r + margin]
        moved.append(min(behind)[1] if behind else p)
    return moved


def holes(out, partial, top, r_hole, radius, count):
    g, moved = grid(partial, radius), []
    for p in out:
        around = within(g, p, radius) if p[1] <= top else []
        hole = len(around) >= count and min(math.dist(p, q) for q in around) > r_hole
        moved.append(min(around, key=lambda q: math.dist(p, q)) if hole else p)
    return moved


def scores(out, truth, top):
    g = grid(truth, TAU)
    sample = random.Random(1).sample(truth, 4096)
    og, sg = grid(out, TAU), grid(sample, 0.05)
    hit = [bool(within(g, p, TAU)) for p in out]
    low = [h for h, p in zip(hit, out) if p[1] <= top]
    recall = sum(1 for p in sample if within(og, p, TAU)) / len(sample)
    precision = sum(hit) / len(out)
    def nearest(p, gg, cloud):
        for r in (0.01, 0.03, 0.1):
            c = within(gg, p, r)
            if c:
                return min(math.dist(p, q) for q in c)
        return min(math.dist(p, q) for q in cloud)
    og5 = grid(out, 0.05)
    cd = 0.5 * (statistics.mean(nearest(p, sg, sample) for p in out) +
                statistics.mean(nearest(q, og5, out) for q in sample))
    return precision, sum(low) / max(1, len(low)), recall, 1e3 * cd


def main():
    mode, args = sys.argv[1], [float(a) for a in sys.argv[2:]]
    rows = [r for r in csv.DictReader(open(ROWS)) if float(r["low_recall_input"]) >= 0.15]
    counts, table, moved_share = {}, {"model": [], "moved": []}, []
    with tempfile.TemporaryDirectory() as tmp:
        for r in random.Random(0).sample(rows, VIEWS):
            mesh, view = r["name"].split("/")
            view = f"{int(view):03d}"
            truth = read_pcd(f"{DATA}/visible_complete/{mesh}.pcd")
            partial = read_pcd(f"{DATA}/partial/{mesh}/{view}.pcd")
            out = complete(MODEL, partial, read_pcd(f"{DATA}/complete/{mesh}.pcd"), 0.05, tmp)
            top = min(p[1] for p in truth) + BAND
            if mode == "where":
                g, pg = grid(truth, TAU), grid(partial, 0.02)
                side = 1 if sum(p[2] for p in partial) > 0 else -1
                half = 0.3 * max(abs(p[2]) for p in truth)
                for p in (p for p in out if p[1] <= top):
                    where = "near" if p[2] * side > half else "far" if p[2] * side < -half else "under"
                    key = (where, "within 0.02 of the input" if within(pg, p, 0.02) else "away from it")
                    c = counts.setdefault(key, [0, 0])
                    c[0] += 1
                    c[1] += not within(g, p, TAU)
                continue
            if mode == "beams":
                corners = [list(map(float, line.split())) for line in open(f"{DATA}/boxes/{mesh}/{view}.txt")]
                moved = beams(out, partial, sensor_in_canonical(corners), *args)
            else:
                moved = holes(out, partial, top, args[0], args[1], int(args[2]))
            moved_share.append(sum(a != b for a, b in zip(out, moved)) / len(out))
            table["model"].append(scores(out, truth, top))
            table["moved"].append(scores(moved, truth, top))
    if mode == "where":
        total = sum(c[0] for c in counts.values())
        for key, (n, miss) in sorted(counts.items()):
            print(f"{key[0]}, {key[1]}: {n / total:.3f} of the band's points, {miss / n:.3f} off the truth")
        return
    for name, rows_ in table.items():
        print(name, "precision %.3f low_precision %.3f recall %.3f CD-L1 x1e3 %.2f" %
              tuple(statistics.mean(x[i] for x in rows_) for i in range(4)))
    print("moved %.3f of the points" % statistics.mean(moved_share))


if __name__ == "__main__":
    main()

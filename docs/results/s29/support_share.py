#!/usr/bin/env python3
"""Session 29: how much of a published completion the scan supports (the node's point_support,
core/point_support.h), on test views: the share of the completion's points within R of the
measured points (seen), else within R of their mirror image (mirror), else neither (guessed),
by quartile of input points; and a side-view picture coloured by that class.

Usage (repository root, built tool, gnuplot):
  python3 docs/results/s29/support_share.py [--views-per-mesh 8] [--radius 0.01] [--picture PNG]
The clouds are in the canonical frame (car length 1): R 0.01 is 4.5 cm on a 4.5 m car.
"""
import argparse
import glob
import math
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../..")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from nearest_training_car import read_pcd  # noqa: E402
from side_view_picture import complete  # noqa: E402


def within(points, cloud, r):
    """For each point, whether some point of `cloud` is within r (a hash grid of cell r)."""
    grid = {}
    for q in cloud:
        grid.setdefault(tuple(int(math.floor(v / r)) for v in q), []).append(q)
    r2, out = r * r, []
    for p in points:
        c = [int(math.floor(v / r)) for v in p]
        hit = False
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for q in grid.get((c[0] + dx, c[1] + dy, c[2] + dz), ()):
                        if (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2 <= r2:
                            hit = True
                            break
                    if hit:
                        break
                if hit:
                    break
            if hit:
                break
        out.append(hit)
    return out


def classify(completion, partial, r):
    seen = within(completion, partial, r)
    mirrored = within(completion, [(p[0], p[1], -p[2]) for p in partial], r)
    return ["seen" if s else "mirror" if m else "guessed" for s, m in zip(seen, mirrored)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=os.path.join(ROOT, "data/cars"))
    ap.add_argument("--model", default=os.path.join(ROOT, "models/online_landau.pt"))
    ap.add_argument("--views-per-mesh", type=int, default=8)
    ap.add_argument("--radius", type=float, default=0.01)
    ap.add_argument("--picture", help="side views of four views coloured by class")
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for mesh_dir in sorted(glob.glob(os.path.join(a.data, "test/partial/*"))):
            mesh = os.path.basename(mesh_dir)
            box_cloud = read_pcd(os.path.join(a.data, f"test/complete/{mesh}.pcd"))
            for path in sorted(glob.glob(os.path.join(mesh_dir, "*.pcd")))[: a.views_per_mesh]:
                partial = read_pcd(path)
                completion = complete(a.model, partial, box_cloud, 0.05, tmp)
                classes = classify(completion, partial, a.radius)
                rows.append((len(partial), mesh, os.path.basename(path), completion, partial, classes))
    rows.sort(key=lambda row: row[0])
    print("| views (input points) | seen | mirror only | guessed |")
    print("|---|---|---|---|")
    quarter = len(rows) // 4
    for q in range(4):
        part = rows[q * quarter: (q + 1) * quarter if q < 3 else len(rows)]
        share = {k: statistics.mean(row[5].count(k) / len(row[5]) for row in part)
                 for k in ("seen", "mirror", "guessed")}
        print(f"| {len(part)} ({part[0][0]}-{part[-1][0]}) | {share['seen']:.1%} | "
              f"{share['mirror']:.1%} | {share['guessed']:.1%} |")
    if a.picture:
        draw(a.picture, [rows[int(f * (len(rows) - 1))] for f in (0.95, 0.7, 0.4, 0.1)], a.radius)


def draw(out, picked, r):
    colours = {"seen": "red", "mirror": "orange", "guessed": "grey"}
    with tempfile.TemporaryDirectory() as tmp:
        gp = [f"set terminal pngcairo size 1600,{300 * len(picked)}", f"set output '{out}'",
              f"set multiplot layout {len(picked)},2", "set size ratio -1", "set key outside",
              "set xrange [-0.6:0.6]", "set yrange [-0.3:0.3]"]
        for i, (n, mesh, view, completion, partial, classes) in enumerate(picked):
            dat = os.path.join(tmp, f"v{i}.dat")
            with open(dat, "w") as f:
                f.writelines("%g %g\n" % (p[0], p[1]) for p in partial)
                for k in colours:
                    f.write("\n\n")
                    f.writelines("%g %g\n" % (p[0], p[1])
                                 for p, c in zip(completion, classes) if c == k)
            gp.append(f"set title \"{mesh}/{view}, {n} pts: input (side)\" noenhanced")
            gp.append(f"plot '{dat}' index 0 using 1:2 with dots lc rgb 'red' notitle")
            gp.append(f"set title \"completion by support (within {r} of the scan / its mirror)\"")
            gp.append("plot " + ", ".join(
                f"'{dat}' index {j + 1} using 1:2 with points pt 7 ps 0.25 lc rgb '{colour}' "
                f"title '{name}'" for j, (name, colour) in enumerate(colours.items())))
        gp.append("unset multiplot")
        script = os.path.join(tmp, "p.gp")
        with open(script, "w") as f:
            f.write("\n".join(gp) + "\n")
        subprocess.run(["gnuplot", script], check=True)
    print(out)


if __name__ == "__main__":
    main()

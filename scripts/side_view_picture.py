#!/usr/bin/env python3
"""Side views of chosen views (the test split unless --split): the input, the network's own points, the completion with the
surface projection (the default of `complete` and `eval`), and the truth, one row per view (docs/RESULTS.md,
"Projecting onto the measured surface").

Usage: scripts/side_view_picture.py --out PNG [--model M] [--data DIR] [--radius R]
                                    [--complete-surface mesh|visible] [--split test|val|train]
                                    [--truth-points N] [--near-half] [--before OLD_MODEL]
                                    [--densest-side N | MESH/VIEW ...]
--densest-side N picks the N views with the most points low on both wheel positions (the
views whose input shows the wheels), at most one per mesh. --truth-points N draws a random
N-point subset of the truth (the output's density: 2,048 for the node), --near-half only the
points on the input's side of the car (canonical z of the input's sign), so the far side's wheels
do not blur the near side's. --before OLD_MODEL replaces the network's-points column with
OLD_MODEL's completion (projected with the same radius): the old model beside the new one on the
same views. Needs the built tool and gnuplot.
"""
import argparse
import glob
import os
import random
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nearest_training_car import read_pcd, write_pcd  # noqa: E402  the package's binary PCDs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = os.path.join(ROOT, "build/devel/lib/lidar_completion/lidar_completion")


def densest_side_views(data, split, n):
    """Views with the most points low (canonical y < -0.08) over both wheel positions."""
    scored = []
    for path in glob.glob(os.path.join(data, split, "partial/*/*.pcd")):
        low = [p for p in read_pcd(path) if p[1] < -0.08]
        front = sum(1 for p in low if 0.2 < p[0] < 0.45)
        rear = sum(1 for p in low if -0.45 < p[0] < -0.2)
        mesh = os.path.basename(os.path.dirname(path))
        scored.append((min(front, rear), mesh, os.path.splitext(os.path.basename(path))[0]))
    picked, meshes = [], set()
    for _, mesh, view in sorted(scored, reverse=True):
        if mesh not in meshes:
            picked.append(f"{mesh}/{view}")
            meshes.add(mesh)
        if len(picked) == n:
            break
    return picked


def complete(model, partial, complete_cloud, radius, tmp):
    """The tool's completion of a canonical partial view, back in the canonical frame. The view is
    handed over as a sensor-frame cloud (z up) in a box of length 1 at the origin, so the tool's
    canonical frame is the data set's; the box's width and height are the extents of
    `complete_cloud`, the mesh's every-triangle cloud (its box)."""
    across = [p[2] for p in complete_cloud]  # the canonical frame: x length, y up, z across
    up = [p[1] for p in complete_cloud]
    sensor = os.path.join(tmp, "in.pcd")
    write_pcd(sensor, [(p[0], -p[2], p[1]) for p in partial])
    out = os.path.join(tmp, f"out_{radius}.pcd")
    subprocess.run([TOOL, "complete", "--model", model, "--in", sensor, "--out", out,
                    "--box-center", "0,0,0", "--box-size",
                    f"1,{max(across) - min(across)},{max(up) - min(up)}", "--box-yaw", "0", "--canonical",
                    "--threads", "2", "--surface-projection", str(radius)],
                   check=True, stdout=subprocess.DEVNULL)
    return read_pcd(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("views", nargs="*", help="MESH/VIEW of the split")
    ap.add_argument("--split", default="test", choices=["test", "val", "train"],
                    help="the data set's split the views come from (train: does the model draw "
                         "what it was trained on?)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--model", default=os.path.join(ROOT, "models/online_landau.pt"))
    ap.add_argument("--data", default=os.path.join(ROOT, "data/cars"))
    ap.add_argument("--radius", type=float, default=0.05)
    ap.add_argument("--densest-side", type=int, default=0)
    ap.add_argument("--complete-surface", choices=["mesh", "visible"], default="mesh",
                    help="the truth column: every triangle (default) or the visible surface")
    ap.add_argument("--truth-points", type=int, default=0,
                    help="draw a random subset of this many truth points (0: all)")
    ap.add_argument("--near-half", action="store_true",
                    help="draw only the points on the input's side of the car")
    ap.add_argument("--before", metavar="OLD_MODEL",
                    help="draw OLD_MODEL's projected completion in the second column")
    a = ap.parse_args()
    if a.truth_points < 0:
        sys.exit("side_view_picture.py: --truth-points must be >= 0")
    for model in [a.model] + ([a.before] if a.before else []):
        if not os.path.isfile(model):
            sys.exit(f"side_view_picture.py: no model file {model!r}")
    views = a.views or densest_side_views(a.data, a.split, a.densest_side or 4)
    truth_folder = "visible_complete" if a.complete_surface == "visible" else "complete"
    second = (f"before: {os.path.basename(os.path.dirname(os.path.abspath(a.before)))}/"
              f"{os.path.basename(a.before)}" if a.before else "network's points")
    third = f"projected (radius {a.radius})" if not a.before else "now: " + os.path.basename(a.model)
    titles = ["input", second, third,
              "ground truth" + (" (visible surface)" if a.complete_surface == "visible" else "")
              + (f", {a.truth_points} pts" if a.truth_points else "")
              + (", near half" if a.near_half else "")]
    colours = ["red", "blue", "blue", "black"]
    with tempfile.TemporaryDirectory() as tmp:
        gp = [f"set terminal pngcairo size 2000,{300 * len(views)}", f"set output '{a.out}'",
              f"set multiplot layout {len(views)},4", "set size ratio -1", "unset key",
              "set xrange [-0.6:0.6]", "set yrange [-0.3:0.3]"]
        for row, view in enumerate(views):
            mesh, number = view.split("/")
            partial = read_pcd(os.path.join(a.data, f"{a.split}/partial/{mesh}/{number}.pcd"))
            box_cloud = read_pcd(os.path.join(a.data, f"{a.split}/complete/{mesh}.pcd"))
            truth = (box_cloud if truth_folder == "complete" else
                     read_pcd(os.path.join(a.data, f"{a.split}/{truth_folder}/{mesh}.pcd")))
            if a.truth_points and a.truth_points < len(truth):
                truth = random.Random(row).sample(truth, a.truth_points)
            second_cloud = (complete(a.before, partial, box_cloud, a.radius, tmp) if a.before
                            else complete(a.model, partial, box_cloud, 0, tmp))
            clouds = [partial, second_cloud, complete(a.model, partial, box_cloud, a.radius, tmp),
                      truth]
            if a.near_half:
                side = 1 if sum(p[2] for p in partial) > 0 else -1
                clouds = [[p for p in c if p[2] * side > 0] for c in clouds]
            dat = os.path.join(tmp, f"row{row}.dat")
            with open(dat, "w") as f:
                for cloud in clouds:
                    f.writelines("%g %g\n" % (p[0], p[1]) for p in cloud)
                    f.write("\n\n")
            for k in range(4):
                label = f"{mesh}/{number}, {len(partial)} pts: " if k == 0 else ""
                gp.append(f"set title \"{label}{titles[k]} (side)\" noenhanced")
                gp.append(f"plot '{dat}' index {k} using 1:2 with dots lc rgb '{colours[k]}'")
        gp.append("unset multiplot")
        script = os.path.join(tmp, "picture.gp")
        with open(script, "w") as f:
            f.write("\n".join(gp) + "\n")
        subprocess.run(["gnuplot", script], check=True)
    print(a.out)


if __name__ == "__main__":
    main()

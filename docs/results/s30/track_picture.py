#!/usr/bin/env python3
"""Side and top views of tracks written by `track-eval --dump DIR --dump-age N`: this sweep's
points, the completion from them alone, the track's accumulated points, the completion from
those, and the truth (the true box's canonical frame). Rows: tracks picked at evenly spaced
quantiles of this sweep's points (the densest first).

Usage: docs/results/s30/track_picture.py DIR AGE --out PNG [--rows 4] [--records R.csv]
Needs gnuplot.
"""
import argparse
import csv
import glob
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from nearest_training_car import read_pcd  # noqa: E402

COLUMNS = [("sweep", "this sweep", "red"), ("single", "completed from it", "blue"),
           ("accumulated", "the track's sweeps", "red"), ("completed", "completed from them", "blue"),
           ("truth", "truth (visible surface)", "black")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("age", type=int)
    ap.add_argument("--out", required=True)
    ap.add_argument("--rows", type=int, default=4)
    ap.add_argument("--records", help="track-eval records: the mesh and scores in the titles")
    a = ap.parse_args()
    tracks = sorted(int(os.path.basename(p).split("_")[0])
                    for p in glob.glob(os.path.join(a.dir, f"*_{a.age}_sweep.pcd")))
    if not tracks:
        sys.exit(f"track_picture.py: no *_{a.age}_sweep.pcd in {a.dir}")
    info = {}
    if a.records:
        with open(a.records, newline="") as f:
            for r in csv.DictReader(f):
                if int(r["track_sweeps"]) == a.age:
                    info[int(r["track_id"])] = r
    sweeps = {t: read_pcd(os.path.join(a.dir, f"{t}_{a.age}_sweep.pcd")) for t in tracks}
    ranked = sorted(tracks, key=lambda t: -len(sweeps[t]))
    step = max(1, (len(ranked) - 1) // max(1, a.rows - 1))
    chosen = ranked[::step][:a.rows]
    with tempfile.TemporaryDirectory() as tmp:
        gp = [f"set terminal pngcairo size 2400,{520 * len(chosen)}", f"set output '{a.out}'",
              f"set multiplot layout {2 * len(chosen)},5", "set size ratio -1", "unset key",
              "set xrange [-0.6:0.6]", "set yrange [-0.3:0.3]"]
        for row, t in enumerate(chosen):
            r = info.get(t, {})
            clouds = {}
            for name, _, _ in COLUMNS:
                path = (os.path.join(a.dir, f"{r['mesh']}_truth.pcd") if name == "truth" and r
                        else os.path.join(a.dir, f"{t}_{a.age}_{name}.pcd"))
                clouds[name] = read_pcd(path) if os.path.exists(path) else []
            dat = os.path.join(tmp, f"row{row}.dat")
            with open(dat, "w") as f:
                for view in ((0, 1), (0, 2)):
                    for name, _, _ in COLUMNS:
                        f.writelines("%g %g\n" % (p[view[0]], p[view[1]]) for p in clouds[name])
                        f.write("\n\n")
            scores = {"single": "cd_l1_single", "completed": "cd_l1_accumulated"}
            for v, view_name in enumerate(("side", "top")):
                for k, (name, title, colour) in enumerate(COLUMNS):
                    label = f"track {t} {r.get('mesh', '')}: " if k == 0 else ""
                    if name in scores and r:
                        title += f", CD-L1 {float(r[scores[name]]):.1f}"
                    title += f", {len(clouds[name])} pts" if name in ("sweep", "accumulated") else ""
                    gp.append(f"set title \"{label}{title} ({view_name})\" noenhanced")
                    gp.append(f"plot '{dat}' index {v * len(COLUMNS) + k} using 1:2 with dots "
                              f"lc rgb '{colour}'")
        gp.append("unset multiplot")
        script = os.path.join(tmp, "picture.gp")
        with open(script, "w") as f:
            f.write("\n".join(gp) + "\n")
        subprocess.run(["gnuplot", script], check=True)
    print(a.out)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Side, top and front views of complete clouds (PCN's canonical frame: length along +x with the
front at +x, up +y), one row per cloud: how session 22 reviewed the sweethome3d-furniture cars.

Usage: docs/results/s22/review_views.py OUT.png CLOUD.pcd ...
  e.g. docs/results/s22/review_views.py docs/results/s22/sh3d_meshes_1.png \
         data/cars/test/complete/fg_golf.pcd data/cars_splice_sh3d/train/complete/sh_*.pcd
Needs gnuplot.
"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../scripts"))
from nearest_training_car import read_pcd  # noqa: E402  the package's binary PCDs


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, clouds = sys.argv[1], sys.argv[2:]
    tmp = tempfile.mkdtemp()
    lines = [f"set terminal pngcairo size 1400,{260 * len(clouds)}", f"set output '{out}'",
             "set termoption noenhanced",
             f"set multiplot layout {len(clouds)},3", "unset key", "set size ratio -1",
             "set yrange [-0.35:0.35]"]
    for i, path in enumerate(clouds):
        table = os.path.join(tmp, f"{i}.txt")
        with open(table, "w") as f:
            f.writelines(f"{p[0]} {p[1]} {p[2]}\n" for p in read_pcd(path))
        name = os.path.splitext(os.path.basename(path))[0]
        lines += [f"set title '{name}: side (front at +x)'", "set xrange [-0.55:0.55]",
                  f"plot '{table}' u 1:2 w dots lc rgb 'black'",
                  f"set title '{name}: top'", f"plot '{table}' u 1:3 w dots lc rgb 'black'",
                  f"set title '{name}: front (x > 0.2)'", "set xrange [-0.35:0.35]",
                  f"plot '{table}' u ($1 > 0.2 ? $3 : 1/0):2 w dots lc rgb 'black'"]
    lines.append("unset multiplot")
    subprocess.run(["gnuplot"], input="\n".join(lines), text=True, check=True)


if __name__ == "__main__":
    main()

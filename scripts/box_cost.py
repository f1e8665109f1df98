#!/usr/bin/env python3
"""What the cluster segmenter's boxes cost the completion, paired per car segment.

Reads `lidar_completion segment-eval --model M --records R.csv` records (the car segments called
vehicles). With one file: the completion from the fitted box (A) against the one from the true
box (B), and the true box turned by 180 degrees. With two files of the same drive (the same
segments in the same order, checked): the fitted boxes of A against those of B, for example
`--no-vehicle-boxes` against the default, or two models. Per metric: means, the paired mean
difference B - A, its bootstrap 95% interval (car segments resampled) and the Wilcoxon p-value
(scripts/paired_stats.py); called when the interval excludes 0.

Usage: scripts/box_cost.py RECORDS.csv [RECORDS_B.csv] [--boot 2000]
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paired_stats import bootstrap_ci, wilcoxon_signed_rank  # noqa: E402

KEY = ("frame", "truth", "points", "distance")


def car_rows(path):
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.DictReader(f) if r["truth"] == "car" and r["vehicle"] == "1"]
    except (OSError, KeyError) as e:
        sys.exit(f"box_cost.py: cannot read car records from {path}: {e}")
    if not rows or float(rows[0]["cd_l1_fitted_box"]) < 0:
        sys.exit(f"box_cost.py: {path} has no completion scores (run segment-eval with --model)")
    return rows


def paired_line(label, a, b, boot):
    diffs = [y - x for x, y in zip(a, b)]
    lo, hi = bootstrap_ci(diffs, boot)
    _, p = wilcoxon_signed_rank(diffs)
    n = len(diffs)
    called = "yes" if not lo <= 0 <= hi else "no"
    return (f"| {label} | {n} | {sum(a) / n:.4g} | {sum(b) / n:.4g} | {sum(diffs) / n:+.4g} | "
            f"[{lo:+.4g}, {hi:+.4g}] | {p:.2g} | {called} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("records", nargs="+")
    parser.add_argument("--boot", type=int, default=2000)
    args = parser.parse_args()
    if len(args.records) > 2:
        sys.exit("box_cost.py: give one or two records files")
    a = car_rows(args.records[0])
    col = lambda rows, k: [float(r[k]) for r in rows]
    print("| comparison | n | A | B | B - A | 95% CI | Wilcoxon p | called |")
    print("|---|---|---|---|---|---|---|---|")
    if len(args.records) == 1:
        for m in ("cd_l1", "f1"):
            print(paired_line(f"{m}: fitted box (A) vs true box (B)", col(a, f"{m}_fitted_box"),
                              col(a, f"{m}_true_box"), args.boot))
        print(paired_line("cd_l1: true box (A) vs true box turned 180 degrees (B)",
                          col(a, "cd_l1_true_box"), col(a, "cd_l1_true_box_reversed"), args.boot))
        return
    b = car_rows(args.records[1])
    if [tuple(r[k] for k in KEY) for r in a] != [tuple(r[k] for k in KEY) for r in b]:
        sys.exit("box_cost.py: the two files hold different segments (not the same drive?)")
    for m in ("cd_l1", "f1"):
        print(paired_line(f"{m}: fitted box, A vs B", col(a, f"{m}_fitted_box"),
                          col(b, f"{m}_fitted_box"), args.boot))


if __name__ == "__main__":
    main()

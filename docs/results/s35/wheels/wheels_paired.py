#!/usr/bin/env python3
"""Session 35's rule for candidate W (docs/results/s35/wheels/rule.md): two evaluations' rows
(objects.csv of `lidar_completion eval`, the same views), paired by view, B - A: CD-L1, F1 and
precision over every view; low-band precision, precision, low_kept and kept over the dense views
(the input covers at least 15% of the truth's low band). Bootstrap over views, as
scripts/paired_stats.py does. A and B may each be several files joined by commas, one per
training seed: they are pooled as one sample, the k-th file of A paired with the k-th of B.

Usage: wheels_paired.py A.csv[,A2.csv...] B.csv[,B2.csv...] [--dense 0.15]"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "..", "scripts"))
from paired_stats import bootstrap_ci, wilcoxon_signed_rank  # noqa: E402


def rows(paths):
    """The rows of comma-joined files by (set, name); with several files each name gets "#k"
    (k = 1, 2, ...: the file's place), so that two seeds' views stay apart."""
    files = paths.split(",")
    out = {}
    for k, path in enumerate(files, 1):
        suffix = f"#{k}" if len(files) > 1 else ""
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                out[(r["set"], r["name"] + suffix)] = r
    return out


def table(a, b, keys, metrics, label):
    for metric in metrics:
        pairs = [(float(a[k][metric]), float(b[k][metric])) for k in keys
                 if a[k].get(metric) and b[k].get(metric)]
        diffs = [y - x for x, y in pairs]
        lo, hi = bootstrap_ci(diffs)
        _, p = wilcoxon_signed_rank(diffs)
        n = len(pairs)
        if n == 0:
            print(f"| {label} | {metric} | 0 | - | - | - | - | - | - |")
            continue
        print(f"| {label} | {metric} | {n} | {sum(x for x, _ in pairs) / n:.4f} | "
              f"{sum(y for _, y in pairs) / n:.4f} | {sum(diffs) / n:+.4f} | [{lo:+.4f}, {hi:+.4f}] | "
              f"{p:.2g} | {'yes' if not lo <= 0 <= hi else 'no'} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--dense", type=float, default=0.15)
    args = ap.parse_args()
    if args.a.count(",") != args.b.count(","):
        sys.exit("wheels_paired.py: A and B must list as many files (one per seed)")
    a, b = rows(args.a), rows(args.b)
    keys = sorted(k for k in a if k in b)
    # What the input covers is the view's, not the model's: from A's row, or B's where A's rows
    # predate the column (session 25's).
    def low_input(k):
        return a[k].get("low_recall_input") or b[k].get("low_recall_input")

    dense = [k for k in keys if low_input(k) and float(low_input(k)) >= args.dense]
    print(f"\nA = {args.a}, B = {args.b}; B - A paired by view\n")
    print("| views | metric | n | A | B | B - A | 95% CI | Wilcoxon p | called |")
    print("|---|---|---|---|---|---|---|---|---|")
    table(a, b, keys, ["cd_l1_x1e3", "f1", "precision"], "all")
    table(a, b, dense, ["low_precision", "precision", "low_kept", "kept", "cd_l1_x1e3"],
          f"dense (low_recall_input >= {args.dense})")


if __name__ == "__main__":
    main()

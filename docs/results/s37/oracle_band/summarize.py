#!/usr/bin/env python3
"""Session 37: the test-time fit probe's rows (bench/test_time_fit_probe.cpp, oracle mode: the
global feature fitted to the whole truth) on a model's dense views, summarised: CD-L1 (network
points and projected), precision over all points and in the wheels' band (projected, as the node
publishes), without and with the fit. Means over views with a 95% bootstrap interval of the
paired difference. Usage: summarize.py ROWS.csv [ROWS.csv ...]"""
import csv
import random
import sys


def mean(x):
    return sum(x) / len(x)


def interval(d, reps=4000):
    rng = random.Random(1)
    means = sorted(mean([rng.choice(d) for _ in d]) for _ in range(reps))
    return means[int(0.025 * reps)], means[int(0.975 * reps)]


PAIRS = [("CD-L1, network points", "base_cd", "fit_cd"),
         ("CD-L1, projected", "base_proj_cd", "fit_proj_cd"),
         ("F1, projected", "base_f1", "fit_f1"),
         ("precision, projected", "base_precision", "fit_precision"),
         ("band precision, projected", "base_low_precision", "fit_low_precision")]

for path in sys.argv[1:]:
    rows = list(csv.DictReader(open(path)))
    print(f"\n{path}: {len(rows)} views, low_recall_input mean "
          f"{mean([float(r['low_recall_input']) for r in rows]):.3f}\n")
    print("| figure | encoder's feature | fitted to the whole truth | difference | 95% CI |")
    print("|---|---|---|---|---|")
    for label, a, b in PAIRS:
        ok = [r for r in rows if r[a] != "nan" and r[b] != "nan"]
        x, y = [float(r[a]) for r in ok], [float(r[b]) for r in ok]
        lo, hi = interval([q - p for p, q in zip(x, y)])
        print(f"| {label} | {mean(x):.4f} | {mean(y):.4f} | {mean(y) - mean(x):+.4f} | "
              f"[{lo:+.4f}, {hi:+.4f}] |")

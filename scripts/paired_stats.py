#!/usr/bin/env python3
"""Paired comparison of two evaluations (lidar_completion eval --out A, --out B).

Objects are paired by (set, name) from each folder's objects.csv, so both models must have been
evaluated on the same views. Per metric: mean of A, mean of B, the mean paired difference B - A,
a bootstrap 95% interval of that mean (resampling objects), and the two-sided Wilcoxon
signed-rank p-value (normal approximation with tie and zero corrections; n is in the hundreds).
A difference is called only when its interval excludes 0.

Usage: scripts/paired_stats.py EVAL_A EVAL_B [--metric M ...] [--boot 2000] [--seed 1]
Pure Python (the machine has no numpy); functions are unit-tested in test/test_paired_stats.py.
"""
import argparse
import csv
import math
import os
import random
import sys

DEFAULT_METRICS = ["cd_l1_x1e3", "cd_l2_x1e3", "f1", "fidelity_x1e3", "mmd_x1e3"]


def read_objects(folder):
    path = os.path.join(folder, "objects.csv")
    rows = {}
    try:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                rows[(row["set"], row["name"])] = row
    except OSError as e:
        sys.exit(f"paired_stats.py: cannot read {path}: {e.strerror} (run `lidar_completion eval --out {folder}`)")
    return rows


def mesh_of(view_name):
    """The source mesh of a view ('fg_bmw3/12' -> 'fg_bmw3'); a name without '/' is its own."""
    return view_name.split("/", 1)[0]


def paired_values(a_rows, b_rows, set_name, metric):
    """(a, b) values of the objects of one set present in both with the metric computed."""
    pairs = []
    for key, a in a_rows.items():
        b = b_rows.get(key)
        if key[0] != set_name or b is None or not a.get(metric) or not b.get(metric):
            continue
        pairs.append((float(a[metric]), float(b[metric])))
    return pairs


def _normal_sf(z):
    return 0.5 * math.erfc(z / math.sqrt(2.0))


def wilcoxon_signed_rank(diffs):
    """Two-sided p-value of the Wilcoxon signed-rank test (Pratt: zeros dropped; normal
    approximation with the tie correction of the variance). Returns (W+, p)."""
    d = [x for x in diffs if x != 0.0]
    n = len(d)
    if n == 0:
        return 0.0, 1.0
    order = sorted(range(n), key=lambda i: abs(d[i]))
    ranks = [0.0] * n
    i = 0
    tie_term = 0.0
    while i < n:
        j = i
        while j + 1 < n and abs(d[order[j + 1]]) == abs(d[order[i]]):
            j += 1
        rank = (i + j) / 2.0 + 1.0
        for k in range(i, j + 1):
            ranks[order[k]] = rank
        t = j - i + 1
        tie_term += t ** 3 - t
        i = j + 1
    w_plus = sum(r for r, x in zip(ranks, d) if x > 0)
    mean = n * (n + 1) / 4.0
    var = n * (n + 1) * (2 * n + 1) / 24.0 - tie_term / 48.0
    if var <= 0:
        return w_plus, 1.0
    z = (abs(w_plus - mean) - 0.5) / math.sqrt(var)  # continuity correction
    return w_plus, min(1.0, 2.0 * _normal_sf(max(z, 0.0)))


def bootstrap_ci(diffs, boot=2000, seed=1, level=0.95):
    """Percentile bootstrap interval of the mean of diffs (objects resampled with replacement)."""
    if not diffs:
        return float("nan"), float("nan")
    rng = random.Random(seed)
    n = len(diffs)
    return percentile_interval([sum(diffs[rng.randrange(n)] for _ in range(n)) / n
                                for _ in range(boot)], level)


def percentile_interval(replicates, level=0.95):
    """The central `level` interval of bootstrap replicates (nearest-rank percentiles)."""
    means = sorted(replicates)
    return (means[int((1 - level) / 2 * (len(means) - 1))],
            means[int((1 + level) / 2 * (len(means) - 1))])


def compare(a_rows, b_rows, metrics, boot, seed):
    out = []
    for set_name in sorted({k[0] for k in a_rows}):
        for metric in metrics:
            pairs = paired_values(a_rows, b_rows, set_name, metric)
            if len(pairs) < 2:
                continue
            diffs = [b - a for a, b in pairs]
            lo, hi = bootstrap_ci(diffs, boot, seed)
            _, p = wilcoxon_signed_rank(diffs)
            out.append({"set": set_name, "metric": metric, "n": len(pairs),
                        "mean_a": sum(a for a, _ in pairs) / len(pairs),
                        "mean_b": sum(b for _, b in pairs) / len(pairs),
                        "diff": sum(diffs) / len(diffs), "ci_lo": lo, "ci_hi": hi, "p": p,
                        "called": not (lo <= 0.0 <= hi)})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--metric", action="append")
    ap.add_argument("--boot", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rows = compare(read_objects(args.a), read_objects(args.b), args.metric or DEFAULT_METRICS, args.boot, args.seed)
    print(f"A = {args.a}, B = {args.b}; difference B - A, paired by object\n")
    print("| set | metric | n | A | B | B - A | 95% CI (bootstrap) | Wilcoxon p | called |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['set']} | {r['metric']} | {r['n']} | {r['mean_a']:.4g} | {r['mean_b']:.4g} | "
              f"{r['diff']:+.4g} | [{r['ci_lo']:+.4g}, {r['ci_hi']:+.4g}] | {r['p']:.2g} | "
              f"{'yes' if r['called'] else 'no'} |")


if __name__ == "__main__":
    main()

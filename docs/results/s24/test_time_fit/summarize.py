#!/usr/bin/env python3
"""Summarises the test-time fit probe's rows (bench/test_time_fit_probe.cpp --csv): means and the
paired difference fit - base with a 95% bootstrap interval over views. Usage: summarize.py CSV..."""
import csv
import random
import sys


def bootstrap(d, n=2000, seed=1):
    rng = random.Random(seed)
    means = sorted(sum(rng.choice(d) for _ in d) / len(d) for _ in range(n))
    return means[int(0.025 * n)], means[int(0.975 * n)]


for path in sys.argv[1:]:
    rows = [r for r in csv.DictReader(open(path)) if r.get("fit_f1")]  # a killed run's last row
    if not rows:
        continue
    mean = lambda k: sum(float(r[k]) for r in rows) / len(rows)
    print(f"{path}: {len(rows)} views")
    for a, b in (("base_cd", "fit_cd"), ("base_proj_cd", "fit_proj_cd"), ("base_f1", "fit_f1")):
        d = [float(r[b]) - float(r[a]) for r in rows]
        lo, hi = bootstrap(d)
        print(f"  {a:13s} {mean(a):8.3f} -> {mean(b):8.3f}  diff {sum(d)/len(d):+.3f} [{lo:+.3f}, {hi:+.3f}]")

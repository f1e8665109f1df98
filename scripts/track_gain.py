#!/usr/bin/env python3
"""What completing a track's accumulated sweeps gives over each sweep alone, paired per completion.

Reads `lidar_completion track-eval --records R.csv` records (one or more drives: the files are
concatenated, tracks kept apart by file). A = the sweep alone, B = the track's accumulated sweeps.
Per metric and per band of track age (sweeps of the track completed so far): means, the paired
mean difference B - A, and its 95% interval with whole tracks resampled (a track's completions
are not independent of each other: the same car, sweeps 0.1 s apart); called when the interval
excludes 0. Also the Wilcoxon p-value over completions (scripts/paired_stats.py), for reference.

Usage: scripts/track_gain.py RECORDS.csv [MORE.csv ...] [--boot 2000]
"""
import argparse
import csv
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paired_stats import percentile_interval, wilcoxon_signed_rank  # noqa: E402

AGES = [(1, 1), (2, 5), (6, 10), (11, 20), (21, 10**9)]
METRICS = [("cd_l1", "CD-L1 x1e3"), ("f1", "F1@1%")]


NEEDED = ("track_id", "track_sweeps", "cd_l1_single", "cd_l1_accumulated", "f1_single",
          "f1_accumulated")


def read_records(paths):
    rows = []
    for k, path in enumerate(paths):
        try:
            with open(path, newline="") as f:
                reader = csv.DictReader(f)
                missing = [c for c in NEEDED if c not in (reader.fieldnames or [])]
                if missing:
                    sys.exit(f"track_gain.py: {path} is not a track-eval records file (no column "
                             f"{missing[0]}; write one with track-eval --records)")
                for r in reader:
                    r["track"] = f"{k}:{r['track_id']}"
                    rows.append(r)
        except OSError as e:
            sys.exit(f"track_gain.py: cannot read track records from {path}: {e}")
    if not rows:
        sys.exit("track_gain.py: the records hold no completions")
    return rows


def track_bootstrap(rows, metric, boot, seed=1):
    """95% interval of the mean B - A over completions, whole tracks resampled."""
    by_track = {}
    for r in rows:
        d = float(r[f"{metric}_accumulated"]) - float(r[f"{metric}_single"])
        by_track.setdefault(r["track"], []).append(d)
    tracks = list(by_track.values())
    rng = random.Random(seed)
    means = []
    for _ in range(boot):
        total, n = 0.0, 0
        for _ in range(len(tracks)):
            t = tracks[rng.randrange(len(tracks))]
            total += sum(t)
            n += len(t)
        means.append(total / n)
    return percentile_interval(means), len(tracks)


def line(label, rows, metric, boot):
    a = [float(r[f"{metric}_single"]) for r in rows]
    b = [float(r[f"{metric}_accumulated"]) for r in rows]
    n = len(a)
    diffs = [y - x for x, y in zip(a, b)]
    (lo, hi), tracks = track_bootstrap(rows, metric, boot)
    _, p = wilcoxon_signed_rank(diffs)
    called = "yes" if not lo <= 0 <= hi else "no"
    return (f"| {label} | {n} | {tracks} | {sum(a) / n:.4g} | {sum(b) / n:.4g} | "
            f"{sum(diffs) / n:+.4g} | [{lo:+.4g}, {hi:+.4g}] | {p:.2g} | {called} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("records", nargs="+")
    parser.add_argument("--boot", type=int, default=2000)
    args = parser.parse_args()
    rows = read_records(args.records)
    print("A = the sweep alone, B = the track's accumulated sweeps; interval: tracks resampled\n")
    print("| metric, track sweeps | completions | tracks | A | B | B - A | 95% CI | "
          "Wilcoxon p | called |")
    print("|---|---|---|---|---|---|---|---|---|")
    for metric, name in METRICS:
        print(line(f"{name}, all", rows, metric, args.boot))
        for low, high in AGES:
            band = [r for r in rows if low <= int(r["track_sweeps"]) <= high]
            if band:
                label = f"{low}" if low == high else (f"{low}+" if high > 10**8 else
                                                      f"{low}-{high}")
                print(line(f"{name}, {label}", band, metric, args.boot))


if __name__ == "__main__":
    main()

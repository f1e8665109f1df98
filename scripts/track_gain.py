#!/usr/bin/env python3
"""What completing a track's accumulated sweeps gives over each sweep alone, paired per completion.

Reads `lidar_completion track-eval --records R.csv` records (one or more drives: the files are
concatenated, tracks kept apart by file). A = the sweep alone, B = the track's accumulated sweeps.
Per metric and per band of track age (sweeps of the track completed so far): means, the paired
mean difference B - A, and its 95% interval with whole tracks resampled (a track's completions
are not independent of each other: the same car, sweeps 0.1 s apart); called when the interval
excludes 0. Also the Wilcoxon p-value over completions (scripts/paired_stats.py), for reference.

With --base and --new it compares two models instead: the records of two models on one drive
are the same completions row for row (the cars, boxes and sweeps do not depend on the model).
A = the base model, B = the new one (each the mean of several models where --base or --new is
repeated, one per training seed), both read from the `--column` columns (accumulated or single).

With --pair A,B it pairs two other completions of the same records: the cluster path's records
(track-eval --boxes clusters) also hold `tracked_box`, the sweep alone from the box tracker's box
(`single` is from the segmenter's own box there).

Usage: scripts/track_gain.py RECORDS.csv [MORE.csv ...] [--boot 2000] [--pair single,tracked_box]
       scripts/track_gain.py --base S_d1.csv,S_d2.csv --new M1_d1.csv,M1_d2.csv
                             [--new M2_d1.csv,M2_d2.csv] [--column accumulated|single]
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


KEY = ("frame", "track_id", "mesh", "track_sweeps", "points")


def pair_rows(rows, a, b):
    """Rows whose `single` and `accumulated` columns are the records' `a` and `b` completions."""
    for column in (a, b):
        if f"cd_l1_{column}" not in rows[0] or any(r[f"cd_l1_{column}"] == "" for r in rows):
            sys.exit(f"track_gain.py: --pair {a},{b}: the records have no {column} completions "
                     f"(tracked_box: track-eval --boxes clusters)")
    out = []
    for r in rows:
        row = {"track": r["track"], "track_sweeps": r["track_sweeps"]}
        for metric, _ in METRICS:
            row[f"{metric}_single"] = r[f"{metric}_{a}"]
            row[f"{metric}_accumulated"] = r[f"{metric}_{b}"]
        out.append(row)
    return out


def model_rows(base_groups, new_groups, column, key=KEY):
    """Rows pairing the mean of the base models (as `single`) with the mean of the new ones (as
    `accumulated`); each group is one model's records, one file per drive in the same order.
    `key`: the columns that must agree row for row (the track ages are the first base's)."""
    models = []
    for flag, group in [("--base", g) for g in base_groups] + [("--new", g) for g in new_groups]:
        if len(group) != len(base_groups[0]):
            sys.exit(f"track_gain.py: {flag} {','.join(group)} names {len(group)} drives, the first "
                     f"--base {len(base_groups[0])}: give each model's records of the same drives "
                     f"in order")
        models.append(read_records(group))
    first = models[0]
    for model in models[1:]:
        for i, r in enumerate(first):
            if len(model) != len(first) or any(model[i][k] != r[k] for k in key):
                sys.exit(f"track_gain.py: the records are not the same completions (row {i + 2} of "
                         f"the first base): compare records of the same drives, seeds and settings")
    bases, news = models[:len(base_groups)], models[len(base_groups):]
    mean = lambda ms, i, key: str(sum(float(m[i][key]) for m in ms) / len(ms))
    rows = []
    for i, r in enumerate(first):
        row = {"track": r["track"], "track_sweeps": r["track_sweeps"]}
        for metric, _ in METRICS:
            row[f"{metric}_single"] = mean(bases, i, f"{metric}_{column}")
            row[f"{metric}_accumulated"] = mean(news, i, f"{metric}_{column}")
        rows.append(row)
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
    parser.add_argument("records", nargs="*")
    parser.add_argument("--boot", type=int, default=2000)
    parser.add_argument("--base", action="append", default=[],
                        help="the base model's records, one per drive, comma-separated (repeat: "
                             "one per seed)")
    parser.add_argument("--new", action="append", default=[],
                        help="a new model's records of the same drives (repeat: one per seed)")
    parser.add_argument("--column", choices=["accumulated", "single"], default="accumulated")
    parser.add_argument("--ages-may-differ", action="store_true",
                        help="with --base/--new: pair rows whose track ages differ (another "
                             "tracker or tracking frame on the same drives); the bands are the "
                             "first base's ages")
    parser.add_argument("--pair", default="single,accumulated",
                        help="with plain records: the completions A,B to pair (single, "
                             "accumulated, tracked_box; default single,accumulated)")
    args = parser.parse_args()
    if args.base or args.new:
        if not args.base or not args.new or args.records:
            parser.error("--base and --new go together, without plain records")
        key = tuple(k for k in KEY if k != "track_sweeps") if args.ages_may_differ else KEY
        rows = model_rows([g.split(",") for g in args.base], [g.split(",") for g in args.new],
                          args.column, key)
        print(f"A = the mean of {len(args.base)} model(s) ({'; '.join(args.base)}), "
              f"B = the mean of {len(args.new)} model(s) "
              f"({'; '.join(args.new)}); completions: {args.column}; interval: tracks resampled\n")
    elif args.records:
        rows = read_records(args.records)
        a, _, b = args.pair.partition(",")
        names = {"single": "the sweep alone", "accumulated": "the track's accumulated sweeps",
                 "tracked_box": "the sweep alone from the tracker's box"}
        if a not in names or b not in names or a == b:
            parser.error(f"--pair takes two of {', '.join(names)}, got {args.pair}")
        if (a, b) != ("single", "accumulated"):
            rows = pair_rows(rows, a, b)
        print(f"A = {names[a]}, B = {names[b]}; interval: tracks resampled\n")
    else:
        parser.error("give track-eval records, or --base and --new")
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

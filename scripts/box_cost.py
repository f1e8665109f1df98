#!/usr/bin/env python3
"""What the cluster segmenter's boxes cost the completion, paired per car segment.

Reads `lidar_completion segment-eval --model M --records R.csv` records (the car segments called
vehicles). With one file: the completion from the fitted box (A) against the one from the true
box (B), and the true box turned by 180 degrees. With two files of the same drive (the same
segments in the same order, checked): the fitted boxes of A against those of B, for example
`--no-vehicle-boxes` against the default, or two models. Per metric: means, the paired mean
difference B - A, its bootstrap 95% interval (car segments resampled) and the Wilcoxon p-value
(scripts/paired_stats.py); called when the interval excludes 0.

--breakdown (one file): where the gap between the fitted and the true box goes, by what went wrong
with the box: its heading more than 10 degrees off; its centre more than 0.4 m off along the car,
with the cluster seen at least min_seen_length long (3.6 m: taken for whole, the box not grown),
or shorter and grown away from the sensor (at least min_end_face_width, 1.3 m, of width seen: an
end face) or about the middle (a piece of flank); and the rest. The cluster's extents are the
records' `length` and `width` (its smallest box); the thresholds are VehicleBoxConfig's defaults.

Usage: scripts/box_cost.py RECORDS.csv [RECORDS_B.csv] [--boot 2000] [--breakdown]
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


def failure(row):
    """The --breakdown class of one car segment's fitted box."""
    if abs(float(row["box_yaw_deg"])) > 10:
        return "heading more than 10 degrees off"
    if abs(float(row["box_along"])) <= 0.4:
        return "the rest (heading and centre along within 10 degrees and 0.4 m)"
    if float(row["length"]) >= 3.6:
        return "centre off along, cluster taken for whole (>= 3.6 m)"
    if float(row["width"]) >= 1.3:
        return "centre off along, grown away from the sensor (end face)"
    return "centre off along, grown about the middle (flank piece)"


def breakdown(rows):
    """Markdown table: each failure class's segments, share of the fitted-true gap, mean gap."""
    gaps = [float(r["cd_l1_fitted_box"]) - float(r["cd_l1_true_box"]) for r in rows]
    total = sum(gaps)
    classes = {}
    for r, g in zip(rows, gaps):
        classes.setdefault(failure(r), []).append((g, float(r["distance"]), int(r["points"])))
    lines = [f"CD-L1 x1e3, fitted box minus true box: mean {total / len(rows):.2f} over "
             f"{len(rows)} car segments", "",
             "| fitted box | segments | share of segments | share of the gap | mean gap | "
             "median distance (m) | median points |", "|---|---|---|---|---|---|---|"]
    class_gap = {name: sum(g for g, _, _ in members) for name, members in classes.items()}
    for name, members in sorted(classes.items(), key=lambda kv: -class_gap[kv[0]]):
        n = len(members)
        dist = sorted(d for _, d, _ in members)[n // 2]
        pts = sorted(p for _, _, p in members)[n // 2]
        share = class_gap[name] / total if total else float("nan")
        lines.append(f"| {name} | {n} | {n / len(rows):.1%} | {share:.1%} | "
                     f"{class_gap[name] / n:.2f} | {dist:.1f} | {pts} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("records", nargs="+")
    parser.add_argument("--boot", type=int, default=2000)
    parser.add_argument("--breakdown", action="store_true",
                        help="one file: the fitted-true gap by what went wrong with the box")
    args = parser.parse_args()
    if len(args.records) > 2:
        sys.exit("box_cost.py: give one or two records files")
    if args.breakdown and len(args.records) != 1:
        sys.exit("box_cost.py: --breakdown takes one records file")
    a = car_rows(args.records[0])
    if args.breakdown:
        print(breakdown(a))
        return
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

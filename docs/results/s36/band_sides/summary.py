#!/usr/bin/env python3
"""Session 36: band_sides.py's rows of two models, summarised and paired by view: the band's
points and precision on the seen and the unseen side (pooled over the views' points, and the
mean over views), and where B's misses are along the car and in height. Usage: summary.py
A.csv B.csv"""
import csv
import sys


def load(path):
    return {r["name"]: r for r in csv.DictReader(open(path))}


def pooled(rows, side):
    n = sum(int(r[f"{side}_points"]) for r in rows)
    hit = sum(int(r[f"{side}_points"]) * float(r[f"{side}_precision"] or 0) for r in rows)
    return n, hit / n if n else float("nan")


def main():
    a, b = load(sys.argv[1]), load(sys.argv[2])
    names = sorted(set(a) & set(b))
    print(f"{len(names)} dense views; A = {sys.argv[1]}, B = {sys.argv[2]}\n")
    print("| model | side | band points per view | precision (pooled) | check: mean over views of the evaluator's low_precision vs ours |")
    print("|---|---|---|---|---|")
    for label, rows in (("A", [a[k] for k in names]), ("B", [b[k] for k in names])):
        ours = [(int(r["seen_points"]) * float(r["seen_precision"] or 0) +
                 int(r["unseen_points"]) * float(r["unseen_precision"] or 0)) / int(r["band_points"])
                for r in rows]
        ev = [float(r["eval_low_precision"]) for r in rows]
        for side in ("seen", "unseen"):
            n, p = pooled(rows, side)
            print(f"| {label} | {side} | {n / len(rows):.0f} | {p:.4f} | "
                  f"{sum(ev) / len(ev):.4f} vs {sum(ours) / len(ours):.4f} |")
    if "x_points" not in b[names[0]]:
        return
    for key, bins, label in (("x", 10, "canonical x bin (rear -0.5 .. front 0.5)"),
                             ("y", 3, "height above the truth's lowest point (thirds of 0.1)")):
        pts, miss = [0] * bins, [0] * bins
        for k in names:
            for i, v in enumerate(b[k][f"{key}_points"].split(";")):
                pts[i] += int(v)
            for i, v in enumerate(b[k][f"{key}_misses"].split(";")):
                miss[i] += int(v)
        print(f"\nB's band points by {label}: points, misses, miss rate, share of all misses")
        print("| bin | points | misses | miss rate | share of misses |")
        print("|---|---|---|---|---|")
        for i in range(bins):
            rate = miss[i] / pts[i] if pts[i] else float("nan")
            print(f"| {i} | {pts[i]} | {miss[i]} | {rate:.3f} | {miss[i] / sum(miss):.3f} |")


if __name__ == "__main__":
    main()

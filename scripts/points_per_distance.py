"""Points per car against distance, from a data set's index.json (made by `lidar_completion dataset`).

Usage: python3 scripts/points_per_distance.py DATASET/index.json
Prints a markdown table: distance band, views, median / 10th / 90th percentile of the points inside
the box, and the share of those points that hit the car itself (the rest: ground, poles, other cars).
"""
import json
import statistics
import sys


def percentile(values, q):
    values = sorted(values)
    k = (len(values) - 1) * q
    lo, hi = int(k), min(int(k) + 1, len(values) - 1)
    return values[lo] + (values[hi] - values[lo]) * (k - lo)


def main(path):
    views = json.load(open(path))["views"]
    print("| distance (m) | views | median points | p10 | p90 | share on the car |")
    print("|---|---|---|---|---|---|")
    for lo, hi in [(4, 10), (10, 15), (15, 20), (20, 25), (25, 30), (30, 35), (35, 40)]:
        band = [v for v in views if lo <= v["distance_m"] < hi]
        if not band:
            continue
        points = [v["points"] for v in band]
        share = sum(v["points_on_car"] for v in band) / max(1, sum(points))
        print(f"| {lo}-{hi} | {len(band)} | {statistics.median(points):.0f} | {percentile(points, 0.1):.0f} | "
              f"{percentile(points, 0.9):.0f} | {share:.2f} |")
    print(f"\nall: {len(views)} views, median {statistics.median(v['points'] for v in views):.0f} points")


if __name__ == "__main__":
    main(sys.argv[1])

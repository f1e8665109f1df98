#!/usr/bin/env python3
"""The nearest training car: how close the best single training shape comes to each unseen car.

A retrieval oracle for docs/RESULTS.md ("Where the remaining error is"): for every test mesh,
the test-set CD-L1 (x1e3) of a random `--points`-point subset of each training mesh's complete
cloud against the test mesh's complete cloud, both in the canonical frame, measured by
`lidar_completion metrics` as the evaluator measures a completion. A model that only picked
the right training car would score the row minimum; a mean-shape model scores about the
median. With `--model-eval DIR` (an `eval` folder over the test split) the model's per-mesh
mean is printed beside it. The expected oracle with only N of the training cars (a random
subset) is exact: E[min] over all subsets of size N.

Usage: scripts/nearest_training_car.py [--data data/cars] [--model-eval eval/NAME]
       [--points 2048] [--seed 1] [--matrix OUT.csv]
"""
import argparse
import csv
import json
import math
import os
import random
import statistics
import struct
import subprocess
import sys
import tempfile

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
DEFAULT_CLI = os.path.join(ROOT, "build", "devel", "lib", "lidar_completion", "lidar_completion")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paired_stats  # noqa: E402


def read_pcd(path):
    """Points of a binary x y z float PCD (the format the package writes)."""
    with open(path, "rb") as f:
        data = f.read()
    marker = b"DATA binary\n"
    start = data.find(marker)
    if start < 0 or b"FIELDS x y z\n" not in data[:start]:
        raise ValueError(f"{path}: not a binary x y z PCD")
    start += len(marker)
    count = (len(data) - start) // 12
    return [struct.unpack_from("fff", data, start + 12 * i) for i in range(count)]


def write_pcd(path, points):
    header = (
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
        f"WIDTH {len(points)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(points)}\n"
        "DATA binary\n"
    )
    with open(path, "wb") as f:
        f.write(header.encode() + b"".join(struct.pack("fff", *p) for p in points))


def expected_min_of_subset(values, n):
    """E[min of a uniformly random n-subset of values], exactly: the k-th smallest is the
    minimum when it is drawn and the other n - 1 come from the len - k larger ones."""
    if not 1 <= n <= len(values):
        raise ValueError(f"subset size must be in [1, {len(values)}], got {n}")
    ordered = sorted(values)
    total = math.comb(len(ordered), n)
    return sum(v * math.comb(len(ordered) - k - 1, n - 1) for k, v in enumerate(ordered)) / total


def clouds(folder):
    names = sorted(f[:-4] for f in os.listdir(folder) if f.endswith(".pcd"))
    if not names:
        raise ValueError(f"{folder}: no .pcd clouds")
    return names


def cd_matrix(cli, data, points, seed, scratch):
    """{test mesh: {training mesh: CD-L1 x1e3}}."""
    rng = random.Random(seed)
    train_dir, test_dir = os.path.join(data, "train", "complete"), os.path.join(data, "test", "complete")
    subsets = {}
    for name in clouds(train_dir):
        cloud = read_pcd(os.path.join(train_dir, name + ".pcd"))
        subsets[name] = os.path.join(scratch, name + ".pcd")
        write_pcd(subsets[name], rng.sample(cloud, min(points, len(cloud))))
    matrix = {}
    for test in clouds(test_dir):
        gt = os.path.join(test_dir, test + ".pcd")
        row = matrix.setdefault(test, {})
        for name, subset in subsets.items():
            out = subprocess.run([cli, "metrics", "--pred", subset, "--gt", gt, "--threads", "1"],
                                 capture_output=True, text=True)
            if out.returncode != 0:
                raise RuntimeError(f"lidar_completion metrics failed on {subset}: {out.stderr.strip()}")
            row[name] = 1e3 * json.loads(out.stdout)["cd_l1"]
    return matrix


def model_means(eval_dir):
    """{test mesh: (mean CD-L1 x1e3 over its views, views)} of an eval folder."""
    per_mesh = {}
    for (set_name, name), r in paired_stats.read_objects(eval_dir).items():
        if set_name == "test":
            per_mesh.setdefault(paired_stats.mesh_of(name), []).append(float(r["cd_l1_x1e3"]))
    return {m: (statistics.mean(v), len(v)) for m, v in per_mesh.items()}


def report(matrix, model):
    print("| test mesh | model CD-L1 x1e3 (views) | nearest training car | which | median training car |")
    print("|---|---|---|---|---|")
    for test, row in sorted(matrix.items()):
        best = min(row, key=row.get)
        m = f"{model[test][0]:.2f} ({model[test][1]})" if test in model else "-"
        print(f"| {test} | {m} | {row[best]:.2f} | {best} | {statistics.median(row.values()):.2f} |")
    oracle = statistics.mean(min(r.values()) for r in matrix.values())
    line = f"\nMean over test meshes: nearest training car {oracle:.2f}"
    if model and all(t in model for t in matrix):
        line += f", model {statistics.mean(model[t][0] for t in matrix):.2f}"
    print(line + "\n\n| training cars N | expected nearest-car CD-L1 x1e3 |\n|---|---|")
    n_train = len(next(iter(matrix.values())))
    sizes = sorted({1, 2, 4, 8, 16, 24, n_train} & set(range(1, n_train + 1)))
    for n in sizes:
        e = statistics.mean(expected_min_of_subset(list(r.values()), n) for r in matrix.values())
        print(f"| {n} | {e:.2f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=os.path.join(ROOT, "data", "cars"))
    ap.add_argument("--model-eval", help="eval folder over the test split (objects.csv)")
    ap.add_argument("--points", type=int, default=2048)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--matrix", help="write the test x training CD-L1 matrix here (CSV)")
    ap.add_argument("--cli", default=os.environ.get("LIDAR_COMPLETION_CLI", DEFAULT_CLI))
    a = ap.parse_args()
    if a.points < 1:
        sys.exit(f"nearest_training_car: --points must be >= 1, got {a.points}")
    try:
        with tempfile.TemporaryDirectory() as scratch:
            matrix = cd_matrix(a.cli, a.data, a.points, a.seed, scratch)
        model = model_means(a.model_eval) if a.model_eval else {}
    except (OSError, ValueError, RuntimeError) as e:
        sys.exit(f"nearest_training_car: {e}")
    if a.matrix:
        with open(a.matrix, "w", newline="") as f:
            w = csv.writer(f)
            names = sorted(next(iter(matrix.values())))
            w.writerow(["test"] + names)
            for test, row in sorted(matrix.items()):
                w.writerow([test] + [f"{row[n]:.4f}" for n in names])
    report(matrix, model)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Unit test of scripts/nearest_training_car.py: the exact expected minimum, the PCD round trip,
and the retrieval oracle end to end through `lidar_completion metrics` on tiny clouds."""
import itertools
import os
import random
import statistics
import subprocess
import sys
import tempfile
import unittest

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts")
sys.path.insert(0, SCRIPTS)
import nearest_training_car as ntc  # noqa: E402


def cube(rng, n, shift):
    return [(rng.uniform(-1, 1) + shift, rng.uniform(-1, 1), rng.uniform(-1, 1)) for _ in range(n)]


class NearestTrainingCar(unittest.TestCase):
    def test_expected_min_matches_enumeration(self):
        values = [3.0, 1.0, 4.0, 1.5, 9.0, 2.6]
        for n in range(1, len(values) + 1):
            brute = statistics.mean(min(s) for s in itertools.combinations(values, n))
            self.assertAlmostEqual(ntc.expected_min_of_subset(values, n), brute)
        self.assertAlmostEqual(ntc.expected_min_of_subset([1, 2, 3, 4], 2), 10 / 6)
        with self.assertRaises(ValueError):
            ntc.expected_min_of_subset(values, 0)

    def test_pcd_round_trip_and_bad_file(self):
        with tempfile.TemporaryDirectory() as d:
            pts = [(0.5, -1.25, 2.0), (3.0, 4.0, -5.5)]
            ntc.write_pcd(os.path.join(d, "a.pcd"), pts)
            self.assertEqual(ntc.read_pcd(os.path.join(d, "a.pcd")), pts)
            with open(os.path.join(d, "b.pcd"), "w") as f:
                f.write("not a cloud")
            with self.assertRaises(ValueError):
                ntc.read_pcd(os.path.join(d, "b.pcd"))

    def test_oracle_finds_the_identical_training_car(self):
        cli = os.environ.get("LIDAR_COMPLETION_CLI", ntc.DEFAULT_CLI)
        if not os.path.exists(cli):
            self.skipTest(f"no CLI at {cli}")
        rng = random.Random(3)
        with tempfile.TemporaryDirectory() as d:
            for split in ("train", "test"):
                os.makedirs(os.path.join(d, split, "complete"))
            shapes = {name: cube(rng, 64, shift) for name, shift in (("a", 0), ("b", 5), ("c", 10))}
            for name, pts in shapes.items():
                ntc.write_pcd(os.path.join(d, "train", "complete", name + ".pcd"), pts)
            ntc.write_pcd(os.path.join(d, "test", "complete", "b_copy.pcd"), shapes["b"])
            with tempfile.TemporaryDirectory() as scratch:
                m = ntc.cd_matrix(cli, d, 64, 1, scratch)  # all 64 points: no subsampling
            row = m["b_copy"]
            self.assertEqual(min(row, key=row.get), "b")
            self.assertAlmostEqual(row["b"], 0.0, places=6)
            self.assertGreater(row["a"], 1000.0)  # 5 units apart: CD-L1 x1e3 in the thousands
            out = subprocess.run([sys.executable, os.path.join(SCRIPTS, "nearest_training_car.py"),
                                  "--data", d, "--points", "64", "--cli", cli],
                                 capture_output=True, text=True)
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertIn("| b_copy | - | 0.00 | b |", out.stdout)
            bad = subprocess.run([sys.executable, os.path.join(SCRIPTS, "nearest_training_car.py"),
                                  "--data", os.path.join(d, "missing"), "--cli", cli],
                                 capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn("nearest_training_car:", bad.stderr)


if __name__ == "__main__":
    unittest.main()

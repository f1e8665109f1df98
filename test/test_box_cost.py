#!/usr/bin/env python3
"""End to end: `lidar_completion segment-eval --model` on a short drive past opencity's cars (the
CI library) with and without whole-vehicle boxes, and scripts/box_cost.py on its records."""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "scripts", "box_cost.py")
MODEL = os.path.join(HERE, "..", "models", "online_landau.pt")


def segment_eval(cli, records, *extra, seed=3):
    cmd = [cli, "segment-eval", "--source", "opencity", "--split", "train", "--split", "val",
           "--split", "test", "--frames", "3", "--seed", str(seed), "--records", records, *extra]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        raise AssertionError(out.stderr)
    return json.loads(out.stdout)


def box_cost(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


class BoxCost(unittest.TestCase):
    def test_segment_eval_records_and_paired_costs(self):
        cli = os.environ.get("LIDAR_COMPLETION_CLI", "")
        if not os.path.exists(cli):
            self.skipTest(f"no CLI at {cli!r}")
        with tempfile.TemporaryDirectory() as d:
            whole, tight = os.path.join(d, "whole.csv"), os.path.join(d, "tight.csv")
            j = segment_eval(cli, whole, "--model", MODEL)["car_boxes"]
            self.assertGreater(j["car_segments"], 5)
            for key in ("cd_l1_x1e3_fitted_box", "cd_l1_x1e3_true_box", "f1_fitted_box",
                        "median_abs_along_m", "share_reversed"):
                self.assertIn(key, j)
            self.assertGreater(j["cd_l1_x1e3_true_box"], 0)
            segment_eval(cli, tight, "--model", MODEL, "--no-vehicle-boxes")
            # Against the cars' visible surfaces: the same segments, other scores.
            visible = os.path.join(d, "visible.csv")
            v = segment_eval(cli, visible, "--model", MODEL, "--complete-surface", "visible")
            self.assertEqual(v["complete_surface"], "visible")
            self.assertEqual(v["car_boxes"]["car_segments"], j["car_segments"])
            self.assertNotEqual(v["car_boxes"]["cd_l1_x1e3_true_box"], j["cd_l1_x1e3_true_box"])
            with open(whole, newline="") as f:
                cars = [r for r in csv.DictReader(f) if r["truth"] == "car"]
            self.assertTrue(cars)
            self.assertTrue(all(float(r["cd_l1_true_box"]) > 0 for r in cars))
            one = box_cost(whole)
            self.assertEqual(one.returncode, 0, one.stderr)
            self.assertIn("fitted box (A) vs true box (B)", one.stdout)
            two = box_cost(tight, whole)
            self.assertEqual(two.returncode, 0, two.stderr)
            self.assertIn("| cd_l1: fitted box, A vs B |", two.stdout)
            # --breakdown: every car segment in exactly one class of box failure.
            split = box_cost(whole, "--breakdown")
            self.assertEqual(split.returncode, 0, split.stderr)
            rows = [line.split("|") for line in split.stdout.splitlines()
                    if line.startswith("| ") and not line.startswith("| fitted box")]
            n_called = sum(1 for r in cars if r["vehicle"] == "1")
            self.assertEqual(sum(int(r[2]) for r in rows), n_called)
            self.assertIn("share of the gap", split.stdout)
            self.assertNotEqual(box_cost(tight, whole, "--breakdown").returncode, 0)
            # Records of another drive, or without completions, are refused with the reason.
            other = os.path.join(d, "other.csv")
            segment_eval(cli, other, "--model", MODEL, seed=4)
            mismatch = box_cost(whole, other)
            self.assertNotEqual(mismatch.returncode, 0)
            self.assertIn("different segments", mismatch.stderr)
            plain = os.path.join(d, "plain.csv")
            segment_eval(cli, plain)
            refused = box_cost(plain)
            self.assertNotEqual(refused.returncode, 0)
            self.assertIn("--model", refused.stderr)


if __name__ == "__main__":
    unittest.main()

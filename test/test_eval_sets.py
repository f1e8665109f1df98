#!/usr/bin/env python3
"""scripts/eval_sets end to end with the shipped model on a one-view-per-mesh set of opencity's
cars (the CI library): the rule's validation rows are written, a missing set is named and makes
the exit status 1 while the other sets are still written, and bad arguments exit 2."""
import csv
import os
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "scripts", "eval_sets")
MODEL = os.path.join(HERE, "..", "models", "online_landau.pt")


def eval_sets(env, *args):
    return subprocess.run([SCRIPT, *args], capture_output=True, text=True,
                          env={**os.environ, **env})


def rows(folder):
    with open(os.path.join(folder, "objects.csv")) as f:
        return list(csv.DictReader(f))


class EvalSets(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cli = os.environ.get("LIDAR_COMPLETION_CLI", "")
        if not os.path.exists(cls.cli):
            raise unittest.SkipTest(f"no CLI at {cls.cli!r}")
        cls.tmp = tempfile.TemporaryDirectory()
        data = os.path.join(cls.tmp.name, "data")
        cars = os.path.join(data, "cars")
        made = subprocess.run([cls.cli, "dataset", "--source", "opencity", "--views-per-mesh",
                               "1", "--complete-points", "2048", "--out", cars],
                              capture_output=True, text=True)
        if made.returncode != 0:
            raise AssertionError(made.stderr)
        os.symlink(cars, os.path.join(data, "cars_val14"))
        cls.env = {"LIDAR_COMPLETION_CLI": cls.cli, "DATA_ROOT": data,
                   "EVAL_ROOT": os.path.join(cls.tmp.name, "eval"), "THREADS": "1"}

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_validation_rows_are_written(self):
        out = eval_sets(self.env, MODEL, "t", "val")
        self.assertEqual(out.returncode, 0, out.stderr)
        got = rows(os.path.join(self.env["EVAL_ROOT"], "val14_visible_raw_t"))
        self.assertEqual(len(got), 1)
        self.assertGreater(float(got[0]["cd_l1_x1e3"]), 0)

    def test_a_missing_set_is_named_and_the_others_still_run(self):
        out = eval_sets(self.env, MODEL, "t", "after")  # no kitti_sim under DATA_ROOT
        self.assertEqual(out.returncode, 1)
        self.assertIn("FAILED: eval --out", out.stderr)
        self.assertIn("kitti_t", out.stderr)
        for name in ("alltest_mesh_t", "alltest_visible_t", "proto_t"):
            self.assertEqual(len(rows(os.path.join(self.env["EVAL_ROOT"], name))), 1, name)

    def test_bad_arguments_exit_2_with_a_message(self):
        for args, says in ((["only-one"], "usage"), ([MODEL, "t", "test"], "unknown set"),
                           (["no/such/model.pt", "t"], "no model file")):
            out = eval_sets(self.env, *args)
            self.assertEqual(out.returncode, 2, args)
            self.assertIn(says, out.stderr)


if __name__ == "__main__":
    unittest.main()

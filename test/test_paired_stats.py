#!/usr/bin/env python3
"""Unit test of scripts/paired_stats.py on synthetic numbers with known answers."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import paired_stats as ps  # noqa: E402


class PairedStats(unittest.TestCase):
    def test_wilcoxon_all_positive_matches_the_normal_approximation(self):
        # n = 10, W+ = 55, mean 27.5, variance 96.25: z = 27.0 / 9.8107 = 2.7521 -> p = 0.005922
        w, p = ps.wilcoxon_signed_rank([float(i) for i in range(1, 11)])
        self.assertEqual(w, 55.0)
        self.assertAlmostEqual(p, 0.005922, places=5)

    def test_wilcoxon_symmetric_differences_are_not_significant(self):
        w, p = ps.wilcoxon_signed_rank([-3.0, -2.0, -1.0, 1.0, 2.0, 3.0])
        self.assertEqual(w, 10.5)  # ties share ranks: 1.5 + 3.5 + 5.5
        self.assertEqual(p, 1.0)

    def test_wilcoxon_drops_zeros_and_handles_none_left(self):
        self.assertEqual(ps.wilcoxon_signed_rank([0.0, 0.0]), (0.0, 1.0))

    def test_bootstrap_interval_of_a_constant_is_the_constant(self):
        lo, hi = ps.bootstrap_ci([2.0, 2.0, 2.0], boot=200)
        self.assertEqual((lo, hi), (2.0, 2.0))

    def test_bootstrap_interval_covers_a_known_mean(self):
        # Differences 1 +- 0.5 alternating: mean 1, the interval is narrow around it and excludes 0.
        d = [0.5, 1.5] * 100
        lo, hi = ps.bootstrap_ci(d, boot=1000, seed=3)
        self.assertLess(lo, 1.0)
        self.assertGreater(hi, 1.0)
        self.assertGreater(lo, 0.9)
        self.assertLess(hi, 1.1)

    def test_compare_pairs_by_object_and_skips_missing_metrics(self):
        a = {("test", f"v{i}"): {"set": "test", "name": f"v{i}", "cd_l1_x1e3": str(10 + i), "mmd_x1e3": ""}
             for i in range(20)}
        b = {("test", f"v{i}"): {"set": "test", "name": f"v{i}", "cd_l1_x1e3": str(9 + i), "mmd_x1e3": ""}
             for i in range(20)}
        b[("test", "extra")] = {"set": "test", "name": "extra", "cd_l1_x1e3": "100", "mmd_x1e3": ""}
        rows = ps.compare(a, b, ["cd_l1_x1e3", "mmd_x1e3"], boot=500, seed=1)
        self.assertEqual(len(rows), 1)  # no MMD computed: no row
        r = rows[0]
        self.assertEqual(r["n"], 20)
        self.assertAlmostEqual(r["diff"], -1.0)
        self.assertTrue(r["called"])
        self.assertLess(r["p"], 0.001)
        self.assertTrue(math.isclose(r["ci_lo"], -1.0) and math.isclose(r["ci_hi"], -1.0))


if __name__ == "__main__":
    unittest.main()

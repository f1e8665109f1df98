#!/usr/bin/env python3
"""Unit test of scripts/summarize_experiment.py's statistics on synthetic numbers."""
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import summarize_experiment as se  # noqa: E402


def rows(values, metric="cd_l1_x1e3"):
    return {("test", f"car/{i}"): {metric: str(v)} for i, v in enumerate(values)}


class SummarizeExperiment(unittest.TestCase):
    def test_mean_sd_over_seeds(self):
        self.assertEqual(se.mean_sd([]), "-")
        self.assertEqual(se.mean_sd([2.0]), "2 (1 seed)")
        self.assertEqual(se.mean_sd([1.0, 3.0]), "2 ± 1.4")  # sd of {1, 3} = sqrt(2)

    def test_a_constant_shift_is_called_with_a_point_interval(self):
        rng = random.Random(1)
        a = {s: rows([10 + rng.random() for _ in range(40)]) for s in (1, 2, 3)}
        b = {s: rows([float(r["cd_l1_x1e3"]) - 1.0 for r in a[s].values()]) for s in a}
        r = se.paired_by_seed(a, b, "test", "cd_l1_x1e3", boot=300)
        self.assertEqual(r["seeds"], [1, 2, 3])
        self.assertEqual(r["n"], 40)
        self.assertAlmostEqual(r["diff"], -1.0)
        self.assertAlmostEqual(r["ci_lo"], -1.0)
        self.assertAlmostEqual(r["ci_hi"], -1.0)
        self.assertTrue(r["called"])
        self.assertLess(r["p"], 1e-6)

    def test_seed_to_seed_spread_widens_the_interval(self):
        # Every view of seed 1 improves by 1, of seed 2 worsens by 1: over views alone the
        # mean (0) would look exact; resampling seeds shows it is not known.
        a = {s: rows([10.0] * 30) for s in (1, 2)}
        b = {1: rows([9.0] * 30), 2: rows([11.0] * 30)}
        r = se.paired_by_seed(a, b, "test", "cd_l1_x1e3", boot=400)
        self.assertAlmostEqual(r["diff"], 0.0)
        self.assertLessEqual(r["ci_lo"], -0.99)
        self.assertGreaterEqual(r["ci_hi"], 0.99)
        self.assertFalse(r["called"])

    def test_only_common_seeds_and_views_are_paired(self):
        a = {1: rows([5.0, 5.0, 5.0]), 2: rows([5.0, 5.0, 5.0])}
        b = {2: rows([4.0, 4.0]), 3: rows([1.0, 1.0, 1.0])}
        r = se.paired_by_seed(a, b, "test", "cd_l1_x1e3", boot=50)
        self.assertEqual(r["seeds"], [2])
        self.assertEqual(r["n"], 2)
        self.assertAlmostEqual(r["diff"], -1.0)
        self.assertIsNone(se.paired_by_seed(a, {4: rows([1.0])}, "test", "cd_l1_x1e3"))
        self.assertIsNone(se.paired_by_seed(a, b, "kitti", "cd_l1_x1e3"))

    def test_hierarchical_bootstrap_of_symmetric_noise_covers_zero(self):
        rng = random.Random(7)
        d = {s: [rng.gauss(0, 1) for _ in range(200)] for s in range(3)}
        lo, hi = se.hierarchical_bootstrap(d, boot=500, seed=2)
        self.assertLess(lo, 0.0)
        self.assertGreater(hi, 0.0)

    def test_a_difference_carried_by_one_mesh_is_called_over_views_but_not_over_meshes(self):
        # Mesh m1's 20 views all improve by 2, mesh m2's 20 views by 0: over views the mean of
        # 1 looks certain; over meshes it could be 0 (m2 twice), 1 or 2 (m1 twice).
        def views(diff_by_mesh):
            return {("test", f"{m}/{i}"): {"cd_l1_x1e3": str(10.0 - d)}
                    for m, d in diff_by_mesh.items() for i in range(20)}
        a = {s: views({"m1": 0.0, "m2": 0.0}) for s in (1, 2)}
        b = {s: views({"m1": 2.0, "m2": 0.0}) for s in (1, 2)}
        r = se.paired_by_seed(a, b, "test", "cd_l1_x1e3", boot=400)
        self.assertAlmostEqual(r["diff"], -1.0)
        self.assertTrue(r["called"])
        self.assertEqual(r["meshes"], 2)
        self.assertAlmostEqual(r["mesh_ci_lo"], -2.0)
        self.assertAlmostEqual(r["mesh_ci_hi"], 0.0)
        self.assertFalse(r["survives_meshes"])
        self.assertEqual(se.paired_stats.mesh_of("fg_bmw3/12"), "fg_bmw3")
        self.assertEqual(se.paired_stats.mesh_of("frame_0_car_1"), "frame_0_car_1")

    def test_a_shift_on_every_mesh_survives_resampling_the_meshes(self):
        a = {s: {("test", f"m{m}/{i}"): {"f1": "0.3"} for m in range(3) for i in range(5)}
             for s in (1, 2, 3)}
        b = {s: {k: {"f1": "0.35"} for k in a[s]} for s in a}
        r = se.paired_by_seed(a, b, "test", "f1", boot=200)
        self.assertAlmostEqual(r["mesh_ci_lo"], 0.05)
        self.assertAlmostEqual(r["mesh_ci_hi"], 0.05)
        self.assertTrue(r["survives_meshes"])

    def test_only_runs_named_after_a_loss_are_read(self):
        with tempfile.TemporaryDirectory() as root:
            for run in ("seeds512_landau_seed1", "seeds512_weibull_k_1.7_lambda_4.5_seed2",
                        "seeds512_splice_landau_seed1", "online_landau_seed1"):
                os.makedirs(os.path.join(root, run))
                with open(os.path.join(root, run, "log.csv"), "w") as f:
                    f.write("step,loss,val_cd_l1\n1,0.5,-1\n")
            runs = se.read_runs(root, os.path.join(root, "eval"), "seeds512")
            self.assertEqual(sorted(runs), ["landau", "weibull_k_1.7_lambda_4.5"])
            self.assertEqual(sorted(runs["weibull_k_1.7_lambda_4.5"]), [2])

    def test_a_run_still_training_is_left_out_of_the_figures(self):
        def log(step, val):
            return [{"step": str(step), "val_cd_l1": str(val), "seconds_per_step": "0.2"}]
        seeds = {1: {"log": log(20000, 0.016), "results": {"sets": {"test": {"mean": {
                    "cd_l1_x1e3": 15.5}}}}, "objects": None},
                 2: {"log": log(1500, 0.030), "results": None, "objects": None}}
        row = se.loss_row(seeds)
        self.assertEqual((row["seeds"], row["finished"], row["steps"]), (2, 1, 20000))
        self.assertEqual(row["last_val"], "16 (1 seed)")
        self.assertEqual(row["cells"][0], "15.5 (1 seed)")
        self.assertEqual(se.loss_row({2: seeds[2]})["steps"], 0)

    def test_a_log_resumed_after_a_kill_gives_one_row_per_step(self):
        with tempfile.TemporaryDirectory() as root:
            os.makedirs(os.path.join(root, "seeds512_landau_seed1"))
            with open(os.path.join(root, "seeds512_landau_seed1", "log.csv"), "w") as f:
                f.write("step,loss,val_cd_l1\n1,0.5,-1\n2,0.4,-1\n3,0.3,-1\n32,0.31,-1\n"
                        "3,0.29,-1\n4,0.2,0.017\n")
            log = se.read_runs(root, os.path.join(root, "eval"), "seeds512")["landau"][1]["log"]
            self.assertEqual([r["step"] for r in log], ["1", "2", "3", "4"])
            self.assertEqual(log[2]["loss"], "0.29")

    def test_compare_pairs_two_configurations_by_seed_from_eval_folders(self):
        # B is A minus 0.5 CD-L1 on every test view of both seeds; F1 is equal.
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts",
                              "summarize_experiment.py")
        rng = random.Random(2)
        with tempfile.TemporaryDirectory() as root:
            folders = {"a": [], "b": []}
            for seed in (1, 2):
                values = [15 + rng.random() for _ in range(30)]
                for side, shift in (("a", 0.0), ("b", -0.5)):
                    folder = os.path.join(root, f"{side}_seed{seed}")
                    os.makedirs(folder)
                    with open(os.path.join(folder, "objects.csv"), "w") as f:
                        f.write("set,name,cd_l1_x1e3,f1\n")
                        for i, v in enumerate(values):
                            f.write(f"test,car/{i},{v + shift},0.3\n")
                    folders[side].append(folder)
            out = subprocess.run([sys.executable, script, "--compare", ",".join(folders["a"]),
                                  ",".join(folders["b"]), "--boot", "200"],
                                 capture_output=True, text=True, check=True).stdout
            self.assertIn("| test | cd_l1_x1e3 | 2 | 30 | -0.5 | [-0.5, -0.5] |", out)
            self.assertRegex(out, r"\| test \| f1 \| 2 \| 30 \| \+0 \| .* \| no \|")
            bad = subprocess.run([sys.executable, script, "--compare", folders["a"][0],
                                  ",".join(folders["b"])], capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn("as many B folders", bad.stderr)

    def test_kitti_cars_of_one_track_are_resampled_together(self):
        # Two tracks of 100 cars each: B - A is -1 on track 0 and +0.6 on track 1, so the mean
        # difference (-0.2) is called over cars but not once the two tracks are resampled.
        with tempfile.TemporaryDirectory() as root:
            for t in (0, 1):
                with open(os.path.join(root, f"tracklet_{t}.txt"), "w") as f:
                    f.write("".join(f"frame_{i}_car_{t}\n" for i in range(100)))
            tracks = se.load_tracks(root)
        self.assertEqual(tracks["frame_3_car_1"], "tracklet_1")
        self.assertEqual(se.view_group(("kitti:cars", "frame_3_car_1"), tracks), "tracklet_1")
        self.assertEqual(se.view_group(("kitti:cars", "other"), tracks), "other")
        self.assertEqual(se.view_group(("test", "fg_golf/7"), tracks), "fg_golf")
        rng = random.Random(4)
        a = {s: {("kitti:cars", f"frame_{i}_car_{t}"): {"mmd_x1e3": str(1 + rng.random())}
                 for t in (0, 1) for i in range(100)} for s in (1, 2)}
        b = {s: {k: {"mmd_x1e3": str(float(r["mmd_x1e3"]) + (-1.0 if k[1].endswith("_0") else 0.6))}
                 for k, r in a[s].items()} for s in a}
        r = se.paired_by_seed(a, b, "kitti", "mmd_x1e3", boot=300, tracks=tracks)
        self.assertTrue(r["called"])
        self.assertEqual(r["meshes"], 2)
        self.assertFalse(r["survives_meshes"])
        untracked = se.paired_by_seed(a, b, "kitti", "mmd_x1e3", boot=300)
        self.assertEqual(untracked["meshes"], 200)
        self.assertEqual(se.mesh_cells(untracked), "- | -")

    def test_slope_per_doubling_of_an_exact_log_line(self):
        points = [(n, 30.0 - 3.0 * math.log2(n)) for n in (4, 8, 16, 33)]
        self.assertAlmostEqual(se.slope_per_doubling(points), -3.0)
        self.assertTrue(math.isnan(se.slope_per_doubling([(8, 1.0)])))

    def test_scaling_runs_are_read_and_paired_against_the_most_meshes(self):
        # 4 meshes: +2 CD-L1 on every view of both seeds against 33; 8 meshes: +1.
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts",
                              "summarize_experiment.py")
        rng = random.Random(3)
        with tempfile.TemporaryDirectory() as root:
            for seed in (1, 2):
                values = [15 + rng.random() for _ in range(24)]
                for n, shift in ((4, 2.0), (8, 1.0), (33, 0.0)):
                    folder = os.path.join(root, f"scaling_m{n}_seed{seed}")
                    os.makedirs(folder)
                    with open(os.path.join(folder, "results.json"), "w") as f:
                        f.write("{}")
                    with open(os.path.join(folder, "objects.csv"), "w") as f:
                        f.write("set,name,cd_l1_x1e3,f1\n")
                        for i, v in enumerate(values):
                            f.write(f"test,car{i % 3}/{i},{v + shift},0.3\n")
            os.makedirs(os.path.join(root, "scaling_mx_seed1"))  # not a run: ignored
            runs = se.read_scaling(root)
            self.assertEqual(sorted(runs), [4, 8, 33])
            self.assertEqual(sorted(runs[4]), [1, 2])
            prefix = os.path.join(root, "curve")
            out = subprocess.run([sys.executable, script, "--scaling", prefix, "--evals", root,
                                  "--boot", "200"], capture_output=True, text=True,
                                 check=True).stdout
            self.assertIn("| 4 | test cd_l1_x1e3 | 1,2 | 24 | +2 | [+2, +2] | yes |", out)
            self.assertIn("| 8 | test cd_l1_x1e3 | 1,2 | 24 | +1 | [+1, +1] | yes |", out)
            self.assertNotIn("| 33 | test", out)
            with open(prefix + ".dat") as f:
                self.assertEqual(len(f.read().splitlines()), 4)  # header + 3 sizes
            empty = subprocess.run([sys.executable, script, "--scaling", prefix, "--evals",
                                    os.path.join(root, "none")], capture_output=True, text=True)
            self.assertNotEqual(empty.returncode, 0)
            self.assertIn("run scripts/data_scaling", empty.stderr)

    @unittest.skipUnless(os.environ.get("LIDAR_COMPLETION_CLI"), "LIDAR_COMPLETION_CLI not set")
    def test_loss_names_are_the_registry_names(self):
        # LOSS_NAMES is a copy of the C++ registry's names; the CLI's help prints the registry.
        help_text = subprocess.run([os.environ["LIDAR_COMPLETION_CLI"], "loss", "--help"],
                                   capture_output=True, text=True, check=True).stdout
        listed = re.search(r"Loss name: ([a-z0-9_ ]+)", help_text)
        self.assertIsNotNone(listed, help_text)
        self.assertEqual(sorted(listed.group(1).split()), sorted(se.LOSS_NAMES))


if __name__ == "__main__":
    unittest.main()

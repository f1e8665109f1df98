#!/usr/bin/env python3
"""scripts/track_gain.py on hand-made track-eval records: the paired differences by track age,
the interval over whole tracks, and the errors for a missing or foreign file."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "scripts", "track_gain.py")
HEADER = ["frame", "track_id", "mesh", "distance", "track_sweeps", "points",
          "points_accumulated", "sweeps_accumulated", "cd_l1_single", "cd_l1_accumulated",
          "f1_single", "f1_accumulated", "ms_single", "ms_accumulated"]


def write_records(path, tracks=8, sweeps=12):
    """Each track: its first sweep equal both ways, later sweeps 1.0 (+ a track's own offset)
    lower CD-L1 and 0.05 higher F1 accumulated."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(HEADER)
        for t in range(tracks):
            for k in range(1, sweeps + 1):
                gain = 0 if k == 1 else 1.0 + 0.1 * (t % 3)
                w.writerow([k, t, "m", 10, k, 50, 0 if k == 1 else 40 * k, min(k, 5),
                            16 + 0.1 * t, 16 + 0.1 * t - gain, 0.3, 0.3 + (0 if k == 1 else 0.05),
                            3, 5])


def rewrite_records(src, dst, change, extra_columns=()):
    """A copy of `src` with `change(row)` applied to every row (it edits the row in place), and
    `extra_columns` added to the header."""
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    with open(dst, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=HEADER + list(extra_columns))
        w.writeheader()
        for r in rows:
            change(r)
            w.writerow(r)


def shift_records(src, dst, delta):
    """A copy of `src` whose accumulated CD-L1 is `delta` off: another model on the same drive."""
    def shift(r):
        r["cd_l1_accumulated"] = str(float(r["cd_l1_accumulated"]) + delta)
    rewrite_records(src, dst, shift)


def track_gain(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


class TrackGain(unittest.TestCase):
    def test_paired_lines_by_track_age(self):
        with tempfile.TemporaryDirectory() as d:
            a, b = os.path.join(d, "a.csv"), os.path.join(d, "b.csv")
            write_records(a)
            write_records(b, tracks=4)
            out = track_gain(a, b, "--boot", "300")
            self.assertEqual(out.returncode, 0, out.stderr)
            lines = {l.split("|")[1].strip(): l.split("|") for l in out.stdout.splitlines()
                     if l.startswith("| CD-L1") or l.startswith("| F1")}
            first = lines["CD-L1 x1e3, 1"]
            self.assertEqual(first[2].strip(), "12")  # 12 tracks, one first sweep each
            self.assertEqual(first[9].strip(), "no")
            later = lines["CD-L1 x1e3, 6-10"]
            self.assertEqual(later[3].strip(), "12", "the files' tracks are kept apart")
            self.assertLess(float(later[6]), -0.99)
            self.assertEqual(later[9].strip(), "yes")
            self.assertAlmostEqual(float(lines["F1@1%, 11-20"][6]), 0.05, places=4)

    def test_two_models_on_the_same_drives(self):
        """--base/--new pair two models' records row for row: B is the mean of the new models'
        accumulated (or single) columns, and records of other completions are refused."""
        with tempfile.TemporaryDirectory() as d:
            base, new1, new2 = (os.path.join(d, n + ".csv") for n in ("base", "n1", "n2"))
            write_records(base)
            shift_records(base, new1, -0.5)
            shift_records(base, new2, -1.5)
            out = track_gain("--base", base, "--new", new1, "--new", new2, "--boot", "300")
            self.assertEqual(out.returncode, 0, out.stderr)
            row = [l.split("|") for l in out.stdout.splitlines() if l.startswith("| CD-L1 x1e3, all")]
            self.assertAlmostEqual(float(row[0][6]), -1.0, places=3)  # the mean of -0.5 and -1.5
            self.assertEqual(row[0][9].strip(), "yes")
            single = track_gain("--base", base, "--new", new1, "--column", "single", "--boot", "50")
            row = [l.split("|") for l in single.stdout.splitlines()
                   if l.startswith("| CD-L1 x1e3, all")]
            self.assertAlmostEqual(float(row[0][6]), 0.0, places=6)  # only accumulated moved
            other = os.path.join(d, "other.csv")
            write_records(other, tracks=4)
            out = track_gain("--base", base, "--new", other)
            self.assertNotEqual(out.returncode, 0)
            self.assertIn("not the same completions", out.stderr)
            out = track_gain("--base", base + "," + base, "--new", new1)
            self.assertNotEqual(out.returncode, 0)
            self.assertIn("same drives", out.stderr)

    def test_ages_may_differ_pairs_another_trackers_records(self):
        """Another tracker on the same drive gives the same completions other track ages: refused
        by default, paired with --ages-may-differ (the bands then the base's ages)."""
        with tempfile.TemporaryDirectory() as d:
            base, other = os.path.join(d, "base.csv"), os.path.join(d, "other.csv")
            write_records(base)

            def younger_and_worse(r):
                r["track_sweeps"] = str(int(r["track_sweeps"]) + 1)  # a younger track
                r["cd_l1_accumulated"] = str(float(r["cd_l1_accumulated"]) + 0.25)
            rewrite_records(base, other, younger_and_worse)
            out = track_gain("--base", base, "--new", other, "--boot", "50")
            self.assertNotEqual(out.returncode, 0)
            self.assertIn("not the same completions", out.stderr)
            out = track_gain("--base", base, "--new", other, "--ages-may-differ", "--boot", "50")
            self.assertEqual(out.returncode, 0, out.stderr)
            lines = {l.split("|")[1].strip(): l.split("|") for l in out.stdout.splitlines()
                     if l.startswith("| CD-L1")}
            self.assertAlmostEqual(float(lines["CD-L1 x1e3, all"][6]), 0.25, places=6)
            self.assertEqual(lines["CD-L1 x1e3, 1"][2].strip(), "8")  # the base's first sweeps

    def test_pair_picks_the_cluster_paths_columns(self):
        """--pair A,B pairs two completions of one record file: the cluster path's tracked_box
        (here 0.3 below single) against single or accumulated; a file without it is refused."""
        with tempfile.TemporaryDirectory() as d:
            plain, clusters = os.path.join(d, "plain.csv"), os.path.join(d, "clusters.csv")
            write_records(plain)

            def tracked(r):
                r.update(tracker_id=r["track_id"], f1_tracked_box=r["f1_single"],
                         cd_l1_tracked_box=str(float(r["cd_l1_single"]) - 0.3))
            rewrite_records(plain, clusters, tracked,
                            ["tracker_id", "cd_l1_tracked_box", "f1_tracked_box"])
            out = track_gain(clusters, "--pair", "single,tracked_box", "--boot", "200")
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertIn("the sweep alone from the tracker's box", out.stdout)
            row = [l.split("|") for l in out.stdout.splitlines() if l.startswith("| CD-L1 x1e3, all")]
            self.assertAlmostEqual(float(row[0][6]), -0.3, places=6)
            self.assertEqual(row[0][9].strip(), "yes")
            out = track_gain(plain, "--pair", "single,tracked_box")
            self.assertNotEqual(out.returncode, 0)
            self.assertIn("no tracked_box completions", out.stderr)
            out = track_gain(plain, "--pair", "single,nothing")
            self.assertNotEqual(out.returncode, 0)
            self.assertIn("--pair takes two of", out.stderr)

    def test_missing_or_foreign_files_are_named(self):
        out = track_gain("/nonexistent_records.csv")
        self.assertNotEqual(out.returncode, 0)
        self.assertIn("/nonexistent_records.csv", out.stderr)
        with tempfile.TemporaryDirectory() as d:
            other = os.path.join(d, "other.csv")
            with open(other, "w") as f:
                f.write("frame,truth\n1,car\n")
            out = track_gain(other)
            self.assertNotEqual(out.returncode, 0)
            self.assertIn("track-eval", out.stderr)


if __name__ == "__main__":
    unittest.main()

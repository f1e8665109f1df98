#!/usr/bin/env python3
"""scripts/ship_model on a hand-made run and package root: the files copied, a fine-tune's
manifest given its init model's lineage steps and, when it replaces that model, the weights it
started from; a missing run or init manifest is an error naming it."""
import os
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "scripts", "ship_model")

MANIFEST = """format_version: 1
weights_file: model.pt
weights_sha256: {sha}
training:
  dataset: data/x
  split: train
  steps: {steps}
{init}  seed: 1
"""


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def ship(root, run, name):
    env = dict(os.environ, SHIP_MODEL_ROOT=root)
    return subprocess.run(["bash", SCRIPT, run, name], capture_output=True, text=True, env=env)


class ShipModel(unittest.TestCase):
    def test_a_fine_tune_of_the_shipped_model_keeps_its_lineage(self):
        with tempfile.TemporaryDirectory() as d:
            root, run = os.path.join(d, "pkg"), os.path.join(d, "run")
            # The shipped model: itself a fine-tune (24,000 + 4,000 steps).
            write(os.path.join(root, "models", "m.yaml"), MANIFEST.format(
                sha="ab" * 32, steps=4000,
                init="  init_model: models/m.pt as shipped before (weights sha256 00)\n"
                     "  init_steps: 24000\n"))
            write(os.path.join(root, "models", "m.pt"), "old weights")
            write(os.path.join(run, "model.pt"), "new weights")
            write(os.path.join(run, "model.yaml"), MANIFEST.format(
                sha="cd" * 32, steps=4000, init="  init_model: models/m.pt\n"))
            out = ship(root, run, "m")
            self.assertEqual(out.returncode, 0, out.stderr)
            with open(os.path.join(root, "models", "m.pt")) as f:
                self.assertEqual(f.read(), "new weights")
            with open(os.path.join(root, "models", "m.yaml")) as f:
                shipped = f.read()
            self.assertIn("weights_file: m.pt\n", shipped)
            self.assertIn("  init_model: models/m.pt as shipped before (weights sha256 "
                          "abababababababab)\n  init_steps: 28000\n", shipped)
            self.assertEqual(shipped.count("init_model"), 1)

    def test_a_run_from_scratch_is_copied_as_it_is(self):
        with tempfile.TemporaryDirectory() as d:
            root, run = os.path.join(d, "pkg"), os.path.join(d, "run")
            write(os.path.join(run, "model.pt"), "w")
            manifest = MANIFEST.format(sha="ef" * 32, steps=20000, init="")
            write(os.path.join(run, "model.yaml"), manifest)
            out = ship(root, run, "fresh")
            self.assertEqual(out.returncode, 0, out.stderr)
            with open(os.path.join(root, "models", "fresh.yaml")) as f:
                self.assertEqual(f.read(), manifest.replace("weights_file: model.pt",
                                                            "weights_file: fresh.pt"))

    def test_a_missing_run_or_init_manifest_is_named(self):
        with tempfile.TemporaryDirectory() as d:
            root, run = os.path.join(d, "pkg"), os.path.join(d, "run")
            out = ship(root, run, "m")
            self.assertNotEqual(out.returncode, 0)
            self.assertIn("model.pt not found", out.stderr)
            write(os.path.join(run, "model.pt"), "w")
            write(os.path.join(run, "model.yaml"), MANIFEST.format(
                sha="cd" * 32, steps=10, init="  init_model: models/gone.pt\n"))
            out = ship(root, run, "m")
            self.assertNotEqual(out.returncode, 0)
            self.assertIn("gone.yaml (the init model's manifest) not found", out.stderr)
            self.assertFalse(os.path.exists(os.path.join(root, "models", "m.pt")))


if __name__ == "__main__":
    unittest.main()

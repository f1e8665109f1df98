#!/usr/bin/env python3
"""Summarises the loss experiment (scripts/experiment) for docs/RESULTS.md.

Runs are runs/<backbone>_<loss>_seed<s>/ (log.csv) with their evaluations in eval/<same>/
(results.json, objects.csv). Prints, for one backbone:
1. per loss, over its finished (evaluated) seeds only: seeds, steps, mean +- sd of test CD-L1, CD-L2, F1, simulated-KITTI
   Fidelity, MMD and Consistency, real-scan Fidelity, the last validation CD-L1, and the median
   seconds per step of its logs (shared cores: the controlled cost is bench_train's);
2. paired against a reference loss (cd_l1): per metric, the mean per-view difference over the
   seeds both losses have, a hierarchical bootstrap 95% interval (seeds resampled, then views),
   and the Wilcoxon signed-rank p-value of the per-view differences averaged over those seeds;
   a difference is called only when its interval excludes 0. A second interval resamples the
   objects' meshes as well (seeds, then meshes, then views within them; a view's mesh is its
   name before "/"): views of one mesh are not independent, so this one says whether a call
   would survive other test cars. It is reported beside the call, not used for it. Simulated
   KITTI cars are resampled by track (--tracks: one physical car over successive frames).
With --curves PREFIX it also writes PREFIX.dat/.gp/.png: validation CD-L1 against step, mean over
finished seeds, one line per loss (gnuplot).

With --compare A1,A2,... B1,B2,... it compares two configurations instead (eval folders, seed i
of A paired with seed i of B; e.g. two data sets or an added loss term) with the same statistics.

With --scaling PREFIX it summarises the data-scaling runs (scripts/data_scaling) instead:
eval/scaling_m<N>_seed<s>/ per N source meshes, mean +- sd over seeds, each N paired against the
largest, the least-squares change of test CD-L1 per doubling of N, and PREFIX.dat/.gp/.png.

Usage: scripts/summarize_experiment.py [--runs runs] [--evals eval] [--backbone seeds512]
       [--reference cd_l1] [--boot 2000] [--curves docs/results/curves_experiment_seeds512]
       scripts/summarize_experiment.py --compare eval/A_seed1,eval/A_seed2 eval/B_seed1,eval/B_seed2
       scripts/summarize_experiment.py --scaling docs/results/scaling/curve [--evals eval]
Pure Python; the statistics are unit-tested in test/test_summarize_experiment.py.
"""
import argparse
import csv
import glob
import json
import math
import os
import random
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paired_stats  # noqa: E402

TABLE = [("test", "cd_l1_x1e3", "test CD-L1 x1e3"), ("test", "cd_l2_x1e3", "test CD-L2 x1e3"),
         ("test", "f1", "test F1@1%"), ("kitti", "fidelity_x1e3", "KITTI-sim Fidelity x1e3"),
         ("kitti", "mmd_x1e3", "KITTI-sim MMD x1e3"),
         ("kitti", "consistency_x1e3", "KITTI-sim Consistency x1e3"),
         ("real", "fidelity_x1e3", "real Fidelity x1e3")]
PAIRED = [("test", "cd_l1_x1e3"), ("test", "cd_l2_x1e3"), ("test", "f1"),
          ("kitti", "fidelity_x1e3"), ("kitti", "mmd_x1e3")]
# The header cells of mesh_cells(): the interval with the views' groups resampled.
GROUP_COLUMNS = "meshes or tracks: 95% CI with them resampled | excludes 0 |"


def mean_sd(values):
    """'m +- sd' over seeds ('m (1 seed)' for one, '-' for none)."""
    if not values:
        return "-"
    if len(values) == 1:
        return f"{values[0]:.4g} (1 seed)"
    return f"{statistics.mean(values):.4g} ± {statistics.stdev(values):.2g}"


def hierarchical_bootstrap(diffs_by_seed, boot=2000, seed=1, level=0.95):
    """Percentile interval of the mean difference when both seeds and views vary: each
    replicate draws seeds with replacement, then for each drawn seed views with replacement.
    diffs_by_seed: {seed: [per-view difference]} (the same views for every seed)."""
    seeds = sorted(diffs_by_seed)
    if not seeds or not diffs_by_seed[seeds[0]]:
        return float("nan"), float("nan")
    rng = random.Random(seed)
    means = []
    for _ in range(boot):
        total, count = 0.0, 0
        for _ in seeds:
            d = diffs_by_seed[seeds[rng.randrange(len(seeds))]]
            n = len(d)
            total += sum(d[rng.randrange(n)] for _ in range(n))
            count += n
        means.append(total / count)
    return paired_stats.percentile_interval(means, level)


def mesh_bootstrap(diffs_by_seed, meshes, boot=2000, seed=1, level=0.95):
    """Percentile interval of the mean difference when seeds, meshes and views vary: each
    replicate draws seeds with replacement, then (once, for all its seeds: every seed sees the
    same meshes) meshes with replacement, then for each drawn seed and mesh that mesh's views
    with replacement. meshes: the mesh of each view index (the same views for every seed)."""
    seeds = sorted(diffs_by_seed)
    groups = {}
    for i, m in enumerate(meshes):
        groups.setdefault(m, []).append(i)
    groups = list(groups.values())
    if not seeds or not groups:
        return float("nan"), float("nan")
    rng = random.Random(seed)
    means = []
    for _ in range(boot):
        drawn_seeds = [seeds[rng.randrange(len(seeds))] for _ in seeds]
        drawn_meshes = [groups[rng.randrange(len(groups))] for _ in groups]
        total, count = 0.0, 0
        for s in drawn_seeds:
            d = diffs_by_seed[s]
            for g in drawn_meshes:
                total += sum(d[g[rng.randrange(len(g))]] for _ in g)
                count += len(g)
        means.append(total / count)
    return paired_stats.percentile_interval(means, level)


def load_tracks(folder):
    """{car name: track} from a PCN KITTI folder's tracklets/ (tracklet_<i>.txt, one car name
    per line): the simulated KITTI cars of one track are one physical car seen in successive
    frames. {} when the folder is missing (KITTI rows then count as independent cars)."""
    tracks = {}
    for path in glob.glob(os.path.join(folder, "tracklet_*.txt")):
        with open(path) as f:
            for line in f:
                if line.strip():
                    tracks[line.strip()] = os.path.basename(path)[:-len(".txt")]
    return tracks


def view_group(key, tracks):
    """What the second interval resamples a view with: a test view's source mesh, a KITTI car's
    track (when `tracks` knows it), else the object itself."""
    if key[0].startswith("kitti"):
        return tracks.get(key[1], key[1])
    return paired_stats.mesh_of(key[1])


def paired_by_seed(runs_a, runs_b, set_name, metric, boot=2000, seed=1, tracks=None):
    """runs_x: {seed: objects rows} of two losses. The comparison over their common seeds and
    the views every one of them evaluated, or None when there are none. The second interval
    resamples the views' groups (view_group: meshes, KITTI tracks)."""
    common = sorted(set(runs_a) & set(runs_b))
    diffs = {}  # seed -> {view: B - A}
    for s in common:
        diffs[s] = {key: float(b[metric]) - float(a[metric])
                    for key, a in runs_a[s].items()
                    for b in [runs_b[s].get(key)]
                    if key[0].startswith(set_name) and b and a.get(metric) and b.get(metric)}
    views = sorted(set.intersection(*(set(d) for d in diffs.values()))) if diffs else []
    if not views:
        return None
    by_seed = {s: [diffs[s][v] for v in views] for s in common}
    view_means = [statistics.mean(by_seed[s][i] for s in common) for i in range(len(views))]
    lo, hi = hierarchical_bootstrap(by_seed, boot, seed)
    meshes = [view_group(v, tracks or {}) for v in views]
    # Every view its own group (KITTI cars without their tracks): nothing more to resample.
    mesh_lo, mesh_hi = (mesh_bootstrap(by_seed, meshes, boot, seed)
                        if len(set(meshes)) < len(views) else (float("nan"), float("nan")))
    _, p = paired_stats.wilcoxon_signed_rank(view_means)
    return {"seeds": common, "n": len(views), "diff": statistics.mean(view_means),
            "ci_lo": lo, "ci_hi": hi, "p": p, "called": not (lo <= 0.0 <= hi),
            "meshes": len(set(meshes)), "mesh_ci_lo": mesh_lo, "mesh_ci_hi": mesh_hi,
            "survives_meshes": not (mesh_lo <= 0.0 <= mesh_hi)}


def mesh_cells(r):
    """The group-resampled interval's cells; '-' where every view is its own group (KITTI cars
    without their tracks)."""
    if r["meshes"] == r["n"]:
        return "- | -"
    return (f"{r['meshes']}: [{r['mesh_ci_lo']:+.4g}, {r['mesh_ci_hi']:+.4g}] | "
            f"{'yes' if r['survives_meshes'] else 'no'}")


# The loss registry's names (losses/registry.h): a run's name part after the backbone must be one
# of them, or one followed by its parameters ("weibull_k_1.7_lambda_4.5"), so that other runs
# sharing the backbone prefix (seeds512_splice_landau_seed1: a data candidate) are not losses.
# test_summarize_experiment checks this list against the CLI's (the registry's) names.
LOSS_NAMES = ("cd_l1", "cd_l2", "hyper_cd", "hyper_cd_reference", "info_cd", "dcd", "landau",
              "landau_reference", "chi_squared", "extreme_value", "weibull", "log_logistic",
              "gamma", "logistic", "normal")


def is_loss_run(loss):
    return any(loss == n or loss.startswith(n + "_") for n in LOSS_NAMES)


def one_row_per_step(rows):
    """Log rows in step order, one per step, as an uninterrupted run would have logged them.
    Trainers before session 12 resumed a killed run from its last checkpoint by appending: the
    steps after the checkpoint appear twice, and a torn last line glued to the next row reads as
    one row with a far larger step. A step that does not follow the last kept one is a resume:
    the rows from that step on are replaced by the later ones."""
    kept = []
    for r in rows:
        step = r.get("step") or ""
        if not step.isdigit() or None in r or any(v is None for v in r.values()):
            continue  # torn
        while kept and int(kept[-1]["step"]) >= int(step):
            kept.pop()
        kept.append(r)
    return kept


def read_runs(runs_dir, evals_dir, backbone):
    """{loss: {seed: {"log": [rows], "results": dict|None, "objects": rows|None}}}"""
    out = {}
    prefix = backbone + "_"
    for log in sorted(glob.glob(os.path.join(runs_dir, prefix + "*_seed*", "log.csv"))):
        run = os.path.basename(os.path.dirname(log))
        loss, seed = run[len(prefix):run.rindex("_seed")], int(run[run.rindex("_seed") + 5:])
        if not is_loss_run(loss):
            continue
        with open(log) as f:
            rows = one_row_per_step(csv.DictReader(line for line in f if not line.startswith("#")))
        entry = {"log": rows, "results": None, "objects": None}
        result = os.path.join(evals_dir, run, "results.json")
        if os.path.exists(result):
            with open(result) as f:
                entry["results"] = json.load(f)
            entry["objects"] = paired_stats.read_objects(os.path.join(evals_dir, run))
        out.setdefault(loss, {})[seed] = entry
    return out


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return -1.0


def validations(log):
    """The validation CD-L1 values of a log (raw, not x1e3), in step order."""
    return [number(r.get("val_cd_l1")) for r in log if number(r.get("val_cd_l1")) > 0]


def set_mean(results, set_prefix, metric):
    for name, s in results["sets"].items():
        if name.startswith(set_prefix) and metric in s["mean"]:
            return s["mean"][metric]
    return None


def finished(seeds):
    """The evaluated (finished) runs of one loss, by seed: a run still training has no results,
    and its log would mix an earlier step into the figures of finished runs."""
    return {s: e for s, e in sorted(seeds.items()) if e["results"]}


def loss_row(seeds):
    """One loss's table cells, every figure over its finished runs only."""
    done = finished(seeds)
    cells = [mean_sd([v for v in (set_mean(e["results"], t[0], t[1]) for e in done.values())
                      if v is not None]) for t in TABLE]
    vals = [1e3 * v[-1] for v in (validations(e["log"]) for e in done.values()) if v]
    sps = [statistics.median(number(r["seconds_per_step"]) for r in e["log"])
           for e in done.values() if e["log"]]
    steps = min((int(e["log"][-1]["step"]) for e in done.values() if e["log"]), default=0)
    return {"seeds": len(seeds), "finished": len(done), "steps": steps, "cells": cells,
            "last_val": mean_sd(vals), "seconds_per_step": mean_sd(sps)}


def print_tables(runs, reference, boot, tracks):
    print("| loss | seeds (finished) | steps | " + " | ".join(t[2] for t in TABLE) +
          " | last val CD-L1 x1e3 | s/step (logs) |")
    print("|---" * (len(TABLE) + 5) + "|")
    for loss in sorted(runs):
        row = loss_row(runs[loss])
        print(f"| {loss} | {row['seeds']} ({row['finished']}) | {row['steps']} | " +
              " | ".join(row["cells"]) + f" | {row['last_val']} | {row['seconds_per_step']} |")
    if reference not in runs:
        return
    print(f"\nPaired against {reference} (B - A over the seeds both have; intervals over seeds "
          "and views):\n")
    print("| loss | metric | seeds | views | B - A | 95% CI | Wilcoxon p | called | " + GROUP_COLUMNS)
    print("|---|---|---|---|---|---|---|---|---|---|")
    ref = {s: e["objects"] for s, e in runs[reference].items() if e["objects"]}
    for loss in sorted(runs):
        if loss == reference:
            continue
        other = {s: e["objects"] for s, e in runs[loss].items() if e["objects"]}
        for set_name, metric in PAIRED:
            r = paired_by_seed(ref, other, set_name, metric, boot, tracks=tracks)
            if r:
                print(f"| {loss} | {set_name} {metric} | {','.join(map(str, r['seeds']))} | "
                      f"{r['n']} | {r['diff']:+.4g} | [{r['ci_lo']:+.4g}, {r['ci_hi']:+.4g}] | "
                      f"{r['p']:.2g} | {'yes' if r['called'] else 'no'} | {mesh_cells(r)} |")


def render(prefix):
    """PREFIX.png from PREFIX.gp; without gnuplot a message says where the data is."""
    try:
        subprocess.run(["gnuplot", prefix + ".gp"], check=True)
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"summarize_experiment.py: no picture ({e}); the data is in {prefix}.dat",
              file=sys.stderr)


def write_curves(runs, prefix):
    """Validation CD-L1 x1e3 against step, mean over finished seeds, one column per loss."""
    losses = sorted(runs)
    table = {}
    for i, loss in enumerate(losses):
        for entry in finished(runs[loss]).values():
            for r in entry["log"]:
                if number(r.get("val_cd_l1")) > 0:
                    table.setdefault(int(r["step"]), [[] for _ in losses])[i].append(
                        1e3 * number(r["val_cd_l1"]))
    with open(prefix + ".dat", "w") as f:
        f.write("# step " + " ".join(losses) + "  (validation CD-L1 x1e3, mean over seeds)\n")
        for step in sorted(table):
            f.write(f"{step} " + " ".join(f"{statistics.mean(v):.4f}" if v else "NaN"
                                          for v in table[step]) + "\n")
    plots = ", ".join(f"'{prefix}.dat' using 1:{i + 2} with linespoints title '{loss}'"
                      for i, loss in enumerate(losses))
    with open(prefix + ".gp", "w") as f:
        f.write(f"set terminal pngcairo size 900,600 noenhanced\nset output '{prefix}.png'\n"
                "set xlabel 'step'\nset ylabel 'validation CD-L1 x1e3'\nset key top right\n"
                f"set datafile missing 'NaN'\nplot {plots}\n")
    render(prefix)


# The low band's columns (session 26) are absent from older rows: those comparisons are skipped.
COMPARE_METRICS = ["cd_l1_x1e3", "cd_l2_x1e3", "f1", "precision", "recall", "fidelity_x1e3",
                   "mmd_x1e3", "kept", "low_kept", "low_recall", "low_precision"]


def compare_folders(a_folders, b_folders, boot, tracks):
    """Two configurations over seeds, from eval folders matched by position (seed i of A with
    seed i of B): one row per set and metric present in both, B - A."""
    if not a_folders or len(a_folders) != len(b_folders):
        sys.exit("summarize_experiment.py: --compare needs as many B folders as A folders (one per seed)")
    runs_a = {i + 1: paired_stats.read_objects(f) for i, f in enumerate(a_folders)}
    runs_b = {i + 1: paired_stats.read_objects(f) for i, f in enumerate(b_folders)}
    sets = sorted({key[0] for rows in runs_a.values() for key in rows})
    print("| set | metric | seeds | views | B - A | 95% CI | Wilcoxon p | called | " + GROUP_COLUMNS)
    print("|---|---|---|---|---|---|---|---|---|---|")
    for set_name in sets:
        for metric in COMPARE_METRICS:
            r = paired_by_seed(runs_a, runs_b, set_name, metric, boot, tracks=tracks)
            if not r:
                continue
            # A set of a few views (the one real car) says nothing about the views' spread.
            called = ("yes" if r["called"] else "no") if r["n"] >= 10 else "- (under 10 views)"
            print(f"| {set_name} | {metric} | {len(r['seeds'])} | {r['n']} | {r['diff']:+.4g} | "
                  f"[{r['ci_lo']:+.4g}, {r['ci_hi']:+.4g}] | {r['p']:.2g} | {called} | "
                  f"{mesh_cells(r)} |")


def read_scaling(evals_dir):
    """{N: {seed: objects rows}} of the evaluated runs eval/scaling_m<N>_seed<s>/."""
    out = {}
    for result in glob.glob(os.path.join(evals_dir, "scaling_m*_seed*", "results.json")):
        run = os.path.basename(os.path.dirname(result))
        n, seed = run[len("scaling_m"):run.rindex("_seed")], run[run.rindex("_seed") + 5:]
        if n.isdigit() and seed.isdigit():
            out.setdefault(int(n), {})[int(seed)] = paired_stats.read_objects(os.path.dirname(result))
    return out


def rows_mean(rows, set_name, metric):
    values = [float(r[metric]) for key, r in rows.items()
              if key[0].startswith(set_name) and r.get(metric)]
    return statistics.mean(values) if values else None


def slope_per_doubling(points):
    """Least-squares b of y = a + b log2(N) over (N, y) points: the change per doubling."""
    xs = [math.log2(n) for n, _ in points]
    ys = [y for _, y in points]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else float("nan")


def print_scaling(runs, boot, prefix, tracks):
    largest = max(runs)
    print("| source meshes | seeds | " + " | ".join(f"{s} {m}" for s, m in PAIRED) + " |")
    print("|---" * (len(PAIRED) + 2) + "|")
    means = {}
    for n in sorted(runs):
        cells = []
        for set_name, metric in PAIRED:
            values = [v for v in (rows_mean(r, set_name, metric) for r in runs[n].values())
                      if v is not None]
            cells.append(mean_sd(values))
            if (set_name, metric) == ("test", "cd_l1_x1e3") and values:
                means[n] = statistics.mean(values)
        print(f"| {n} | {','.join(map(str, sorted(runs[n])))} | " + " | ".join(cells) + " |")
    print(f"\ntest CD-L1 x1e3 per doubling of the source meshes (least squares over N): "
          f"{slope_per_doubling(sorted(means.items())):+.3g}")
    print(f"\nPaired against {largest} source meshes (B - A, seed i with seed i):\n")
    print("| source meshes | metric | seeds | views | B - A | 95% CI | called | " + GROUP_COLUMNS)
    print("|---|---|---|---|---|---|---|---|---|")
    for n in sorted(set(runs) - {largest}):
        for set_name, metric in PAIRED:
            r = paired_by_seed(runs[largest], runs[n], set_name, metric, boot, tracks=tracks)
            if r:
                print(f"| {n} | {set_name} {metric} | {','.join(map(str, r['seeds']))} | {r['n']} | "
                      f"{r['diff']:+.4g} | [{r['ci_lo']:+.4g}, {r['ci_hi']:+.4g}] | "
                      f"{'yes' if r['called'] else 'no'} | {mesh_cells(r)} |")
    write_scaling_plot(means, prefix)


def write_scaling_plot(means, prefix):
    with open(prefix + ".dat", "w") as f:
        f.write("# source_meshes test_cd_l1_x1e3 (mean over seeds)\n")
        for n in sorted(means):
            f.write(f"{n} {means[n]:.4f}\n")
    with open(prefix + ".gp", "w") as f:
        f.write(f"set terminal pngcairo size 900,600 noenhanced\nset output '{prefix}.png'\n"
                "set logscale x 2\nset xlabel 'training source meshes'\n"
                "set ylabel 'test CD-L1 x1e3 (all test views)'\n"
                f"plot '{prefix}.dat' using 1:2 with linespoints title 'model, mean over seeds'\n")
    render(prefix)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default="runs")
    ap.add_argument("--evals", default="eval")
    ap.add_argument("--backbone", default="seeds512")
    ap.add_argument("--reference", default="cd_l1")
    ap.add_argument("--boot", type=int, default=2000)
    ap.add_argument("--curves")
    ap.add_argument("--compare", nargs=2, metavar=("A", "B"),
                    help="two configurations instead of the loss runs: comma-separated eval "
                         "folders, one per seed, matched by position")
    ap.add_argument("--scaling", metavar="PREFIX",
                    help="the data-scaling runs (eval/scaling_m<N>_seed<s>) instead; the "
                         "picture goes to PREFIX.png")
    ap.add_argument("--tracks", default="data/kitti_sim/cars/tracklets",
                    help="the simulated KITTI cars' tracklets folder: their rows are resampled "
                         "by track in the second interval (missing: each car on its own)")
    args = ap.parse_args()
    tracks = load_tracks(args.tracks)
    if args.scaling:
        runs = read_scaling(args.evals)
        if not runs:
            sys.exit(f"summarize_experiment.py: no evaluated {args.evals}/scaling_m<N>_seed<s>/ "
                     "(run scripts/data_scaling)")
        print_scaling(runs, args.boot, args.scaling, tracks)
        return
    if args.compare:
        compare_folders(*(side.split(",") for side in args.compare), args.boot, tracks)
        return
    runs = read_runs(args.runs, args.evals, args.backbone)
    if not runs:
        sys.exit(f"summarize_experiment.py: no runs {args.runs}/{args.backbone}_<loss>_seed<s>/log.csv")
    print_tables(runs, args.reference, args.boot, tracks)
    if args.curves:
        write_curves(runs, args.curves)


if __name__ == "__main__":
    main()

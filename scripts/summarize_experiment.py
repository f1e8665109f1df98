"""Summarises the loss experiment: per loss, mean and spread over seeds of the evaluation metrics
(eval/<run>/results.json), median seconds per training step (runs/<run>/log.csv), and the last
validation CD-L1. Usage: python3 scripts/summarize_experiment.py runs/ eval/
Prints markdown tables for docs/RESULTS.md."""
import csv
import glob
import json
import os
import statistics
import sys


def mean_sd(values):
    if not values:
        return "-"
    if len(values) == 1:
        return f"{values[0]:.3f} (1 seed)"
    return f"{statistics.mean(values):.3f} ± {statistics.stdev(values):.3f}"


def main(runs, evals):
    rows = {}
    for log in sorted(glob.glob(os.path.join(runs, "online_*_seed*", "log.csv"))):
        run = os.path.basename(os.path.dirname(log))
        loss = run[len("online_"):run.rindex("_seed")]
        seed = run[run.rindex("_seed") + 5:]
        steps = list(csv.DictReader(line for line in open(log) if not line.startswith("#")))
        if not steps:
            continue
        r = rows.setdefault(loss, {"seeds": [], "sps": [], "val": [], "steps": []})
        r["seeds"].append(seed)
        r["steps"].append(int(steps[-1]["step"]))
        r["sps"].append(statistics.median(float(s["seconds_per_step"]) for s in steps))
        vals = [float(s["val_cd_l1"]) for s in steps if float(s["val_cd_l1"]) > 0]
        if vals:
            r["val"].append(1e3 * vals[-1])
        result = os.path.join(evals, run, "results.json")
        if os.path.exists(result):
            for set_name, m in json.load(open(result))["sets"].items():
                for key, value in m["mean"].items():
                    r.setdefault((set_name, key), []).append(value)
    base = statistics.mean(rows["cd_l1"]["sps"]) if "cd_l1" in rows else None
    print("| loss | seeds | steps | test CD-L1 x1e3 | test CD-L2 x1e3 | test F1@1% | KITTI-sim Fidelity x1e3 | KITTI-sim MMD x1e3 | KITTI-sim Consistency x1e3 | real Fidelity x1e3 | s/step | vs CD-L1 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for loss in ["cd_l1", "hyper_cd", "landau"]:
        if loss not in rows:
            continue
        r = rows[loss]
        kitti = [k for k in r if isinstance(k, tuple) and k[0].startswith("kitti:")]
        kname = kitti[0][0] if kitti else None
        sps = statistics.mean(r["sps"])
        print(f"| {loss} | {','.join(r['seeds'])} | {min(r['steps'])} | {mean_sd(r.get(('test', 'cd_l1_x1e3'), []))} | "
              f"{mean_sd(r.get(('test', 'cd_l2_x1e3'), []))} | {mean_sd(r.get(('test', 'f1'), []))} | "
              f"{mean_sd(r.get((kname, 'fidelity_x1e3'), []))} | {mean_sd(r.get((kname, 'mmd_x1e3'), []))} | "
              f"{mean_sd(r.get((kname, 'consistency_x1e3'), []))} | {mean_sd(r.get(('real', 'fidelity_x1e3'), []))} | "
              f"{sps:.3f} | {sps / base:.3f} |" if base else "")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])

"""Prints the per-object table and a summary of a replay recorded by kitti_replay.launch.
Usage: python3 scripts/demo_table.py OUT.bag [MAX_ROWS]"""
import statistics
import sys

import rosbag

STATUS = {0: "ok", 1: "low_quality", 2: "too_few_points", 3: "too_many_points", 4: "non_finite",
          5: "bad_box", 6: "inference_error", 7: "bad_cloud", 8: "tf_error"}
GATE = {0: "-", 1: "within", 2: "exceeded"}


def main(path, max_rows=60):
    rows, stamps = [], []
    with rosbag.Bag(path) as bag:
        for _, msg, _ in bag.read_messages(topics=["/completion_diagnostics"]):
            stamps.append(msg.header.stamp.to_sec())
            for track, q in zip(msg.track_ids, msg.objects):
                rows.append((len(stamps) - 1, track, q))
    if not rows:
        print("no completion diagnostics in", path)
        return 1
    print(f"{'frame':>5} {'track':>6} {'points in':>9} {'+track':>6} {'Fidelity x1e3':>14} {'MMD gate':>9} {'MMD x1e3':>9} {'age s':>6} {'Consist. x1e3':>13} {'latency ms':>10}  status")
    for frame, track, q in rows[:max_rows]:
        def f(v):
            return f"{1e3 * v:.3f}" if v >= 0 else "-"
        age = f"{q.mmd_age:.1f}" if q.mmd_age >= 0 else "-"
        print(f"{frame:>5} {track:>6} {q.points_in:>9} {q.points_accumulated:>6} {f(q.fidelity):>14} {GATE.get(q.mmd_gate, '?'):>9} {f(q.mmd):>9} {age:>6} {f(q.consistency):>13} {q.latency_ms:>10.1f}  {STATUS.get(q.status, q.status)}")
    if len(rows) > max_rows:
        print(f"... {len(rows) - max_rows} more objects")
    ok = [q for _, _, q in rows if q.status in (0, 1)]
    lat = sorted(q.latency_ms for q in ok)
    print(f"\nsummary: {len(stamps)} sweeps, {len(rows)} objects, {len(ok)} completed "
          f"({sum(q.status == 1 for q in ok)} flagged low quality), {len(rows) - len(ok)} not completed")
    if ok:
        tracked = [q for q in ok if q.sweeps_accumulated > 1]
        if tracked:
            print(f"  track accumulation: {len(tracked)} of {len(ok)} completed objects with earlier "
                  f"sweeps' points (median {statistics.median(q.points_accumulated for q in tracked):.0f} "
                  f"points added to a median {statistics.median(q.points_in for q in tracked):.0f}, "
                  f"from {statistics.median(q.sweeps_accumulated for q in tracked):.0f} sweeps)")
        print(f"  Fidelity x1e3 median {1e3 * statistics.median(q.fidelity for q in ok):.3f}")
        gated = [q for q in ok if q.mmd_gate in (1, 2)]
        valued = [q for q in ok if q.mmd >= 0]
        if gated:
            print(f"  MMD gate: {len(gated)} of {len(ok)} completed objects decided "
                  f"({sum(q.mmd_gate == 2 for q in gated)} exceeded max_mmd)")
        if valued:
            print(f"  MMD x1e3 median {1e3 * statistics.median(q.mmd for q in valued):.3f} over the "
                  f"{len(valued)} objects with an exact value (age median "
                  f"{statistics.median(q.mmd_age for q in valued):.1f} s, max {max(q.mmd_age for q in valued):.1f} s)")
        if not gated:
            print("  (no MMD bank)")
        cons = [q.consistency for q in ok if q.consistency >= 0]
        if cons:
            print(f"  Consistency x1e3 median {1e3 * statistics.median(cons):.3f} over {len(cons)} repeated tracks")
        print(f"  latency (message in -> completion out, queue wait included) p50 {lat[len(lat) // 2]:.1f} ms, "
              f"p99 {lat[min(len(lat) - 1, len(lat) * 99 // 100)]:.1f} ms")
        print(f"  per object: inference p50 {statistics.median(q.inference_ms for q in ok):.1f} ms, "
              f"metrics (Fidelity, MMD, Consistency) p50 {statistics.median(q.metrics_ms for q in ok):.1f} ms")
    # Most objects should complete; a run where most fail (a missing transform, say) is a
    # broken demo, not a result.
    if len(ok) < len(rows) / 2:
        reasons = sorted({STATUS.get(q.status, q.status) for _, _, q in rows if q.status not in (0, 1)}, key=str)
        print(f"error: only {len(ok)} of {len(rows)} objects were completed ({', '.join(map(str, reasons))}); "
              f"see {path}'s /completion_diagnostics for the reasons", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 60))

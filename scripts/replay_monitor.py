#!/usr/bin/python3
"""Measures a replay through the completion nodelet in wall time (not a test; docs/BENCHMARKS.md).

Subscribes to the segmented objects going in and the completions coming out, matches them by
header stamp and reports, as one JSON object on stdout when it stops (SIGINT, --duration, or
--idle seconds without input after the first one):
  - end-to-end latency per sweep (input received -> completed_objects received), p50/p99;
  - per object, from completion_diagnostics: latency in the node (arrival -> publication, queue
    wait included), inference and metrics times, and the rest (ROS overhead: conversion,
    canonical frame, TF, messages) = latency - inference - metrics;
  - objects per second, sweeps in and out, inputs without an output, the node's own count of
    dropped inputs (completion_diagnostics and /diagnostics);
  - with --pid-of NODE: the resident memory of the ROS node NODE's process (the one started
    with __name:=NODE), sampled every --rss-every seconds (first, last, max, growth).
With --probe N it measures the ROS overhead instead: it publishes N single-object clouds of
--probe-points points (a car-sized box surface, 10 Hz, wall-clock stamps) on --points and
reports, per object, the wall time from publication to the completed cloud arriving minus the
node's inference and metrics times.
Usage: replay_monitor.py [--input /kitti/objects_segmented] [--duration S] [--idle S]
                         [--pid-of lidar_completion_manager] [--rss-every 10]
       replay_monitor.py --probe 200 [--points /completion/points_in] [--probe-points 2048]
"""
import argparse
import json
import os
import signal
import threading
import time

import random
import struct

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import PointCloud2, PointField
from lidar_completion.msg import CompletedObjectArray, CompletionDiagnostics, SegmentedObjectArray


def percentile(values, q):
    if not values:
        return None
    s = sorted(values)
    return s[min(len(s) - 1, int(q * len(s)))]


def find_pid(needle):
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if f"__name:={needle} " in cmd + " " and "replay_monitor" not in cmd:
            return int(pid)
    return None


def rss_mb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


class Monitor:
    def __init__(self, args):
        self.args = args
        self.lock = threading.Lock()
        self.arrived = {}  # stamp -> (wall time, objects); stamps repeat when a bag loops
        self.sweeps_in = 0
        self.objects_in = 0
        self.sweep_latency_ms = []
        self.node_latency_ms, self.inference_ms, self.metrics_ms, self.overhead_ms = [], [], [], []
        self.objects_out = 0
        self.sweeps_out = 0
        self.first_in = self.last_in = None
        self.last_out = None
        self.dropped_by_node = 0
        # The MMD gate: completed objects with and without a decision; per track, when it was
        # first seen (input stamp) and the age of its exact MMD value on each object.
        self.gate_decided = self.gate_missing = 0
        self.track_first_seen = {}
        self.mmd_ages, self.mmd_ages_settled, self.missing_settled = [], [], 0
        self.rss = []
        self.pid = None
        rospy.Subscriber(args.input, SegmentedObjectArray, self.on_input, queue_size=1000)
        rospy.Subscriber("/completed_objects", CompletedObjectArray, self.on_output, queue_size=1000)
        rospy.Subscriber("/completion_diagnostics", CompletionDiagnostics, self.on_diagnostics, queue_size=1000)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_ros_diagnostics, queue_size=100)

    def on_input(self, msg):
        now = time.monotonic()
        with self.lock:
            self.arrived[msg.header.stamp.to_nsec()] = (now, len(msg.objects))
            self.sweeps_in += 1
            self.objects_in += len(msg.objects)
            self.first_in = self.first_in or now
            self.last_in = now

    def on_output(self, msg):
        now = time.monotonic()
        with self.lock:
            entry = self.arrived.get(msg.header.stamp.to_nsec())
            if entry is not None:
                self.sweep_latency_ms.append(1e3 * (now - entry[0]))
            self.sweeps_out += 1
            self.objects_out += len(msg.objects)
            self.last_out = now

    def on_diagnostics(self, msg):
        with self.lock:
            self.dropped_by_node = max(self.dropped_by_node, msg.dropped_inputs)
            stamp = msg.header.stamp.to_sec()
            for track, q in zip(msg.track_ids, msg.objects):
                if q.status not in (0, 1):
                    continue
                if q.mmd_gate in (1, 2):
                    self.gate_decided += 1
                else:
                    self.gate_missing += 1
                first = self.track_first_seen.setdefault(track, stamp)
                if q.mmd_age >= 0:
                    self.mmd_ages.append(q.mmd_age)
                # "Settled": a track seen for 2 s or more (input stamps) must have a fresh value.
                if track >= 0 and stamp - first >= 2.0:
                    if q.mmd_age >= 0:
                        self.mmd_ages_settled.append(q.mmd_age)
                    else:
                        self.missing_settled += 1
            for q in msg.objects:
                if q.status in (0, 1):
                    self.node_latency_ms.append(q.latency_ms)
                    self.inference_ms.append(q.inference_ms)
                    self.metrics_ms.append(q.metrics_ms)
                    self.overhead_ms.append(q.latency_ms - q.inference_ms - q.metrics_ms)

    def on_ros_diagnostics(self, msg):
        for status in msg.status:
            if status.name.endswith("completion"):
                for kv in status.values:
                    if kv.key == "dropped inputs":
                        with self.lock:
                            self.dropped_by_node = max(self.dropped_by_node, int(kv.value))

    def sample_rss(self):
        if not self.args.pid_of:
            return
        if self.pid is None:
            self.pid = find_pid(self.args.pid_of)
        if self.pid is not None:
            value = rss_mb(self.pid)
            if value is not None:
                self.rss.append((time.monotonic(), value))

    def report(self):
        with self.lock:
            span = (self.last_out - self.first_in) if (self.first_in and self.last_out) else None
            sweeps_in, objects_in = self.sweeps_in, self.objects_in
            r = {
                "sweeps_in": sweeps_in,
                "objects_in": objects_in,
                "sweeps_out": self.sweeps_out,
                "objects_out": self.objects_out,
                "sweeps_without_output": sweeps_in - self.sweeps_out,
                "dropped_inputs_reported_by_node": self.dropped_by_node,
                "wall_seconds": span,
                "objects_per_second": self.objects_out / span if span else None,
                "sweeps_per_second_out": self.sweeps_out / span if span else None,
                "sweep_latency_ms": {"p50": percentile(self.sweep_latency_ms, 0.5),
                                     "p99": percentile(self.sweep_latency_ms, 0.99)},
                "object_latency_in_node_ms": {"p50": percentile(self.node_latency_ms, 0.5),
                                              "p99": percentile(self.node_latency_ms, 0.99)},
                "inference_ms": {"p50": percentile(self.inference_ms, 0.5),
                                 "p99": percentile(self.inference_ms, 0.99)},
                "metrics_ms": {"p50": percentile(self.metrics_ms, 0.5),
                               "p99": percentile(self.metrics_ms, 0.99)},
                "latency_minus_inference_and_metrics_ms": {"p50": percentile(self.overhead_ms, 0.5),
                                                           "p99": percentile(self.overhead_ms, 0.99)},
                "mmd_gate": {"decided": self.gate_decided, "not_checked": self.gate_missing},
                "mmd_age_s": {"p50": percentile(self.mmd_ages, 0.5),
                              "p99": percentile(self.mmd_ages, 0.99),
                              "values": len(self.mmd_ages)},
                "mmd_age_tracks_seen_2s": {"max": max(self.mmd_ages_settled, default=None),
                                           "p99": percentile(self.mmd_ages_settled, 0.99),
                                           "values": len(self.mmd_ages_settled),
                                           "without_value": self.missing_settled},
            }
            if self.rss:
                first, last = self.rss[0][1], self.rss[-1][1]
                # Growth is measured after a warm-up sample (the first minute holds start-up).
                warm = [v for t, v in self.rss if t - self.rss[0][0] >= self.args.warmup] or [first]
                r["rss_mb"] = {"first": first, "after_warmup": warm[0], "last": last,
                               "max": max(v for _, v in self.rss), "samples": len(self.rss),
                               "growth_after_warmup_percent": 100.0 * (last - warm[0]) / warm[0],
                               "series": [[round(t - self.rss[0][0], 1), round(v, 1)] for t, v in self.rss]}
        return r


def probe_cloud(points, seed):
    """A car-sized box surface 12 m ahead (x forward), float32 xyz."""
    rng = random.Random(seed)
    data = bytearray()
    for _ in range(points):
        p = [rng.uniform(-0.5, 0.5) for _ in range(3)]
        face = rng.randrange(6)
        p[face // 2] = 0.5 if face % 2 else -0.5
        data += struct.pack("<fff", 12.0 + 4.4 * p[0], 2.0 + 1.8 * p[1], -1.0 + 1.5 * p[2])
    msg = PointCloud2()
    msg.header.frame_id = "velo_link"
    msg.height, msg.width = 1, points
    msg.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate("xyz")]
    msg.is_bigendian, msg.point_step, msg.row_step, msg.is_dense = False, 12, 12 * points, True
    msg.data = bytes(data)
    return msg


def run_probe(args):
    """Single clouds through the `points` input: end to end minus inference and metrics."""
    lock = threading.Lock()
    sent, received, quality = {}, {}, {}

    def on_completed(msg):
        with lock:
            received[msg.header.stamp.to_nsec()] = time.monotonic()

    def on_diagnostics(msg):
        with lock:
            for q in msg.objects:
                quality[msg.header.stamp.to_nsec()] = q

    pub = rospy.Publisher(args.points, PointCloud2, queue_size=10)
    rospy.Subscriber("/completed", PointCloud2, on_completed, queue_size=100)
    rospy.Subscriber("/completion_diagnostics", CompletionDiagnostics, on_diagnostics, queue_size=100)
    deadline = time.monotonic() + 30
    while pub.get_num_connections() == 0 and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)
    clouds = [probe_cloud(args.probe_points, seed) for seed in range(8)]
    for k in range(args.probe):
        msg = clouds[k % len(clouds)]
        msg.header.stamp = rospy.Time.from_sec(time.time())
        key = msg.header.stamp.to_nsec()
        with lock:
            sent[key] = time.monotonic()
        pub.publish(msg)
        time.sleep(0.1)
    time.sleep(1.0)
    e2e, overhead, inference, metrics, in_node = [], [], [], [], []
    with lock:
        for key, t0 in sent.items():
            if key in received and key in quality:
                q = quality[key]
                total = 1e3 * (received[key] - t0)
                e2e.append(total)
                inference.append(q.inference_ms)
                metrics.append(q.metrics_ms)
                in_node.append(q.latency_ms)
                overhead.append(total - q.inference_ms - q.metrics_ms)
    return {
        "probe_objects": args.probe, "points_per_object": args.probe_points, "completed": len(e2e),
        "end_to_end_ms": {"p50": percentile(e2e, 0.5), "p99": percentile(e2e, 0.99)},
        "in_node_ms": {"p50": percentile(in_node, 0.5), "p99": percentile(in_node, 0.99)},
        "inference_ms": {"p50": percentile(inference, 0.5), "p99": percentile(inference, 0.99)},
        "metrics_ms": {"p50": percentile(metrics, 0.5), "p99": percentile(metrics, 0.99)},
        "ros_overhead_ms": {"p50": percentile(overhead, 0.5), "p99": percentile(overhead, 0.99)},
    }


def emit(report, out):
    """The report as JSON on stdout, and in `out` when given."""
    text = json.dumps(report, indent=2)
    print(text)
    if out:
        with open(out, "w") as f:
            f.write(text + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--input", default="/kitti/objects_segmented")
    parser.add_argument("--duration", type=float, default=0, help="stop after this many wall seconds")
    parser.add_argument("--idle", type=float, default=8, help="stop when no input came for this long")
    parser.add_argument("--pid-of", default="", help="sample the RSS of this ROS node's process")
    parser.add_argument("--rss-every", type=float, default=10)
    parser.add_argument("--warmup", type=float, default=60, help="seconds before the RSS growth baseline")
    parser.add_argument("--out", default="", help="also write the JSON here")
    parser.add_argument("--probe", type=int, default=0, help="measure the ROS overhead with this many clouds")
    parser.add_argument("--points", default="/completion/points_in")
    parser.add_argument("--probe-points", type=int, default=2048)
    args = parser.parse_args(rospy.myargv()[1:])
    rospy.init_node("replay_monitor", disable_signals=True)
    if args.probe:
        emit(run_probe(args), args.out)
        rospy.signal_shutdown("done")
        return
    monitor = Monitor(args)
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    start = time.monotonic()
    next_rss = start
    while not stop.is_set():
        now = time.monotonic()
        if now >= next_rss:
            monitor.sample_rss()
            next_rss = now + args.rss_every
        if args.duration and now - start > args.duration:
            break
        if monitor.last_in is not None and now - monitor.last_in > args.idle:
            break
        time.sleep(0.2)
    time.sleep(2.5)  # the last outputs, and a /diagnostics update (1 Hz) with the final drops
    monitor.sample_rss()
    emit(monitor.report(), args.out)
    rospy.signal_shutdown("done")


if __name__ == "__main__":
    main()

"""Prints one table row per loss from the JSON lines of `lidar_completion loss` on stdin."""
import json
import sys

print(f"{'loss':<20} {'params':<34} {'value':>14}")
for line in sys.stdin:
    row = json.loads(line)
    params = " ".join(f"{k}={v}" for k, v in row["params"].items()) or "-"
    print(f"{row['loss']:<20} {params:<34} {row['value']:14.6e}")

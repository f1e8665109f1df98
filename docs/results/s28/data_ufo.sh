#!/bin/bash
# Session 28: makes data/cars_splice_ufo (the 33 training meshes and ufoai-data's five, 31
# variants each, splicing 0.5; 5 minutes) if it is missing. Called by chain_ufo.sh and
# chain_ufo_scratch.sh; run from the repository root.
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s28
[ -f data/cars_splice_ufo/index.json ] && exit 0
$B dataset --out data/cars_splice_ufo --source flightgear torcs opencity ufoai \
  --views-per-mesh 64 --variants-per-mesh 31 --views-per-variant 16 --seed 1 --threads 2 \
  --aug-splice 0.5 > runs/s28/dataset_ufo.log 2>&1

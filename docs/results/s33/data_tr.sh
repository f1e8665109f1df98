#!/bin/bash
# Session 33: makes data/cars_splice_ufo_tr (session 28's set plus trigger-rally-data's three
# cars: 41 training source meshes, 31 variants each, splicing 0.5; about 5 minutes) if it is
# missing. Called by chain_tr.sh; run from the repository root.
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s33
[ -f data/cars_splice_ufo_tr/index.json ] && exit 0
$B dataset --out data/cars_splice_ufo_tr --source flightgear torcs opencity ufoai triggerrally \
  --views-per-mesh 64 --variants-per-mesh 31 --views-per-variant 16 --seed 1 --threads 2 \
  --aug-splice 0.5 > runs/s33/dataset_tr.log 2>&1

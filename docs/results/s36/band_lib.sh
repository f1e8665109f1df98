# Session 36: what the band candidates' scripts (band_*/run.sh and decide.sh) share. Source it
# from the repository root after setting D to the candidate's folder (and S to the session's
# runs/ and eval/ folder name when it is not s36: session 37 reuses it).
S=${S:-s36}
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE THREADS=1 EVAL_ROOT=eval/$S
B=build/devel/lib/lidar_completion/lidar_completion
R=$D/rows
mkdir -p $R eval/$S

# fetch_parent COMMIT NAME DIR: models/NAME.{pt,yaml} as of COMMIT into DIR (once).
fetch_parent() {
  mkdir -p "$3"
  for ext in pt yaml; do
    [ -f "$3/$2.$ext" ] || git show "$1:models/$2.$ext" > "$3/$2.$ext" || return 1
  done
}

# train ARM: $D/finetune_ARM.yaml, resumable, logged to runs/$S/band_ARM.log.
train() { $B train --config $D/finetune_$1.yaml --resume >> runs/$S/band_$1.log 2>&1; }

# val_rows ARM [MODEL]: the 14 validation meshes' rows (scripts/eval_sets val) into $R.
val_rows() {
  [ -f eval/$S/val14_visible_raw_$1/objects.csv ] ||
    scripts/eval_sets "${2:-runs/$S/band_$1/model.pt}" $1 val > /dev/null || return 1
  cp eval/$S/val14_visible_raw_$1/objects.csv $R/val14_visible_raw_$1.csv
}

# test_rows ARM [MODEL]: all 576 test views, visible surface, projected (as the node publishes),
# into $R.
test_rows() {
  [ -f eval/$S/alltest_visible_$1/objects.csv ] ||
    $B eval --threads 1 --model "${2:-runs/$S/band_$1/model.pt}" --data data/cars \
      --complete-surface visible --out eval/$S/alltest_visible_$1 > /dev/null 2>&1 || return 1
  cp eval/$S/alltest_visible_$1/objects.csv $R/alltest_visible_$1.csv
}

# seed_tables TITLE OUT A1,A2 B1,B2: wheels_paired.py's table of both seeds pooled, then each
# seed's, written to OUT and shown.
seed_tables() {
  local a b
  {
    echo "# $1"
    python3 docs/results/s35/wheels/wheels_paired.py "$3" "$4"
    paste -d' ' <(tr , '\n' <<< "$3") <(tr , '\n' <<< "$4") | while read -r a b; do
      python3 docs/results/s35/wheels/wheels_paired.py "$a" "$b"
    done
  } > "$2"
  cat "$2"
}

# against_p X val|test: the tables of a candidate X (arms x_seed1, x_seed2) against P, the shipped
# model's runs (docs/results/s36/band_from_parent/rows), both seeds pooled, then each seed, into
# $D/decision_SET.md; with test, X's test rows are made first.
against_p() {
  local x=$1 set=${2:-val} prefix=val14_visible_raw P=docs/results/s36/band_from_parent/rows
  if [ "$set" = test ]; then
    prefix=alltest_visible
    test_rows ${x}_seed1 & test_rows ${x}_seed2 & wait
  fi
  seed_tables "rule.md on the $set views: ${x^^} against P, both seeds pooled; then each seed" \
    $D/decision_$set.md $P/${prefix}_p_seed1.csv,$P/${prefix}_p_seed2.csv \
    $R/${prefix}_${x}_seed1.csv,$R/${prefix}_${x}_seed2.csv
}

# Session 36: CP's models and drives (run.sh and decide.sh source it after band_lib.sh).
# model NAME: the model file of CP's arms and of its controls (k1, k2: session 33's runs).
model() {
  case $1 in
    k1) echo models/online_landau_clusters.pt ;;
    k2) echo runs/s33/finetune_clusters_seed2/model.pt ;;
    *) echo runs/s36/band_$1/model.pt ;;
  esac
}
# drives NAME SPLIT DRIVE...: the cluster path as the replay runs it (rule.md), records into $R.
drives() {
  local name=$1 split=$2 d
  shift 2
  local P="--clutter --source all --frames 50 --tracking-world-frame --fixed-frame --parked-only"
  P="$P --boxes clusters --max-accumulated 2048 --split $split"
  for d in "$@"; do
    [ -f $R/drive_${d}_$name.csv ] || $B track-eval --model $(model $name) $P --seed $d \
      --records $R/drive_${d}_$name.csv > $R/drive_${d}_$name.json 2> /dev/null
  done
}
# gain D1 D2: track_gain.py of the candidate's arms (ARMS: CP's two seeds unless set) against
# the controls k1, k2 on drives D1 and D2.
gain() {
  local arms="" a
  for a in k1 k2; do arms="$arms --base $R/drive_$1_$a.csv,$R/drive_$2_$a.csv"; done
  for a in ${ARMS:-cp_seed1 cp_seed2}; do
    arms="$arms --new $R/drive_$1_$a.csv,$R/drive_$2_$a.csv"
  done
  python3 scripts/track_gain.py $arms
}

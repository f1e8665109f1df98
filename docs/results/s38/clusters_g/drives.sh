# Session 38: GK's models (run.sh and decide.sh source it after band_lib.sh and session 36's
# drives.sh, whose drives() and gain() read this model()).
model() {
  case $1 in
    k1) echo runs/s38/parent_k1/online_landau_clusters.pt ;;  # shipped (fetch_parent)
    k2) echo runs/s33/finetune_clusters_seed2/model.pt ;;
    *) echo runs/s38/$1/model.pt ;;
  esac
}
# gain D1 D2: track_gain.py of GK (both seeds) against its controls on drives D1 and D2.
gain() {
  local arms="" a
  for a in k1 k2; do arms="$arms --base $R/drive_$1_$a.csv,$R/drive_$2_$a.csv"; done
  for a in gk_seed1 gk_seed2; do arms="$arms --new $R/drive_$1_$a.csv,$R/drive_$2_$a.csv"; done
  python3 scripts/track_gain.py $arms
}

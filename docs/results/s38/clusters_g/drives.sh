# Session 38: what GK's run.sh and decide.sh share. Source it from the repository root after
# setting D and S: band_lib.sh and session 36's drives.sh (drives, gain), with GK's models and arms.
source docs/results/s36/band_lib.sh
source docs/results/s36/band_clusters/drives.sh
model() {
  case $1 in
    k1) echo runs/s38/parent_k1/online_landau_clusters.pt ;;  # shipped (fetch_parent)
    k2) echo runs/s33/finetune_clusters_seed2/model.pt ;;
    *) echo runs/s38/$1/model.pt ;;
  esac
}
ARMS="gk_seed1 gk_seed2"

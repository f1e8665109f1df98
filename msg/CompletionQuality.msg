# How one completion went, for downstream grasping to decide whether to trust it.
uint8 STATUS_OK=0
uint8 STATUS_LOW_QUALITY=1     # completed, but Fidelity or MMD exceeded its threshold
uint8 STATUS_TOO_FEW_POINTS=2
uint8 STATUS_TOO_MANY_POINTS=3
uint8 STATUS_NON_FINITE=4
uint8 STATUS_BAD_BOX=5
uint8 STATUS_INFERENCE_ERROR=6
uint8 STATUS_BAD_CLOUD=7       # malformed PointCloud2 (missing fields, wrong types, size mismatch)
uint8 STATUS_TF_ERROR=8        # no transform into target_frame within tf_timeout
uint8 status
string status_text
# Canonical-frame values (the paper reports them x1e3); -1 when not computed.
float64 fidelity      # mean squared distance input -> completion
float64 mmd           # CD-L2 to the closest reference car, exact, of this completion or (mmd_refresh budget) of an earlier one of the track: see mmd_age
float64 mmd_age       # seconds of input stamps from the completion `mmd` was computed on to this one: 0 = this completion, -1 = no value yet
# The quality gate's MMD decision for this completion (exact: ReferenceBank::within), whatever mmd_age is.
uint8 MMD_NOT_CHECKED=0   # no bank, compute_mmd off, or the object failed
uint8 MMD_WITHIN=1        # some reference car is within max_mmd in CD-L2
uint8 MMD_EXCEEDED=2      # every reference car is farther than max_mmd: the object is low_quality
uint8 mmd_gate
float64 consistency   # CD-L1 to the previous completion of the same track
uint32 points_in
uint32 points_out       # the network's points
uint32 points_measured  # measured points appended after them (keep_measured_points), else 0
uint32 points_accumulated  # track_accumulation: points of the track's earlier sweeps completed with points_in, else 0
uint32 sweeps_accumulated  # the sweeps those points came from, this one included (1 without track_accumulation)
float64 latency_ms    # wall time from message arrival to publication (queue wait included)
float64 inference_ms  # of which the network
float64 metrics_ms    # of which Fidelity, MMD and Consistency

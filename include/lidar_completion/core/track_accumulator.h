#pragma once
/// What a track has seen over its recent sweeps: a car the robot passes is seen from its front,
/// its side and its back within a few seconds, and its track box puts every sweep's points in the
/// car's own frame. Completing those points instead of the last sweep's alone gives the network
/// evidence on more of the car (docs/RESULTS.md, "What a track has seen").
///
/// The memory lives in each track's box frame (OrientedBox::toBox: metres, origin at the box
/// centre, x along its length), so it follows a moving car as far as its boxes do; a box that
/// jumps (a tracker's error) misplaces the older points by the jump. A box that cannot be the
/// same car's a sweep later (another size, a heading turned too far, a centre moved too fast: a
/// tracker's identity switch or a reused track id) starts the track afresh, so one car's points
/// are never completed as another's.
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <tuple>

#include <Eigen/Geometry>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

struct TrackAccumulationConfig {
  /// Off: every object is completed from its own sweep's points (the behaviour before session 30).
  bool enabled = false;
  /// Metres: earlier sweeps' points are kept one per cube of this side (the newest), so that a
  /// parked car seen for many sweeps is not many copies of its near side. 0.15 m and 256 points
  /// keep every sweep of the 10 Hz replay on 2 cores; 0.05 m and 4,096 gain a quarter more
  /// (validation drives: CD-L1 -2.26 against -1.83) at 2.9x the inference time
  /// (docs/RESULTS.md, "What a track has seen").
  double voxel_size = 0.15;
  /// Seconds of input stamps: older points are dropped (a car seen long ago may have moved
  /// relative to its box, and a stale box is what a tracker hands over after an occlusion).
  double window_s = 3.0;
  /// Per track, earlier sweeps' points kept at most (the oldest dropped first). The network
  /// reads max_input_points of the result (Completer::complete subsamples). The cluster replay
  /// keeps 2,048 in its exact world: at 256 a parked car's memory holds less than one flank and
  /// loses the end seen first; in a drifting odom the larger memory loses (docs/RESULTS.md, "A
  /// parked car's memory holds the whole car").
  std::size_t max_points = 256;
  /// Tracks remembered at most (the least recently seen forgotten; a track not seen within the
  /// window is forgotten anyway). A full track holds ~90 bytes per point (0.35 MB at 4,096).
  std::size_t max_tracks = 256;
  /// The identity check between a track's consecutive boxes (a failed one starts it afresh).
  /// Relative change of the box's length, width or height at most (0.25: a 4.5 m box between
  /// 3.6 and 5.6 m; tracklets keep one size, a tracker's boxes vary a few percent).
  double max_size_change = 0.25;
  /// Degrees the heading may turn between two boxes of a track at most, either way (a heading
  /// flipped end for end would mirror the memory; a car turns about 3 degrees per 0.1 s).
  double max_heading_change_deg = 45;
  /// Metres per second the box centre may move at most, plus 1 m, in the frame the boxes are
  /// given in (a sensor frame adds the ego's speed: two cars passing at 125 km/h each close at
  /// 70 m/s, 8 m a sweep at 10 Hz).
  double max_speed_mps = 70;
  /// The jitter gate: a track whose boxes jitter more than this from sweep to sweep is completed
  /// from its sweep alone (still remembered, so that it accumulates again once its boxes
  /// steady). The jitter is estimated from the last 10 boxes' deviations from the straight line
  /// through the two before each (robust to the smooth motion of a car or the ego): the box
  /// centre's standard deviation per horizontal axis, metres, and the heading's, degrees. Session
  /// 30 measured accumulation still helping at 5 cm and 1 degree and hurting at 10 cm and 2.
  /// 0 turns either test off.
  double max_box_jitter_m = 0.07;
  double max_box_jitter_deg = 1.5;
  /// Metres per second. Given a frame fixed in the world (accumulate's `to_fixed`, e.g. odom), a
  /// track whose box centre moved slower than this over its remembered boxes (at least 3) is
  /// parked: its points are remembered where they were measured in that frame instead of in its
  /// box frame, so that a box that changes from sweep to sweep (the cluster segmenter's) does not
  /// carry them along, and the jitter gate does not hold it back. A track that parks or drives
  /// off has its memory moved into the other frame through that sweep's box (with parked_only
  /// it starts afresh instead). 0: never parked.
  double max_parked_speed_mps = 1.0;
  /// Only parked tracks are completed from their memory; the others from their sweep alone, and
  /// a track that parks starts its fixed-frame memory afresh. For boxes that change from sweep
  /// to sweep (the cluster tracker's), which misplace a memory held in the box frame
  /// (docs/RESULTS.md, "The cluster path's tracker"). Without a fixed frame no track is parked.
  bool parked_only = false;
  /// Throws std::invalid_argument ("<key> must be ..., got <value>") on a bad value.
  void validate() const;
  /// Every field equal (the pipeline keeps its memories under an unchanged config).
  bool operator==(const TrackAccumulationConfig& other) const;
};

/// Thread-safe (one lock around each call: a call costs well under a millisecond beside the
/// network's ~8); calls for one track must come in stamp order.
class TrackAccumulator {
 public:
  explicit TrackAccumulator(TrackAccumulationConfig config);

  struct Result {
    /// The sweep's points, in their order, then the remembered points of earlier sweeps that lie
    /// in no voxel this sweep occupies, in the frame of `points` under `box`.
    PointCloud points;
    std::size_t sweeps = 1;  ///< sweeps that gave `points` a point, this one included
    /// The identity check failed: `box` could not be the track's previous car's, and what the
    /// track had remembered was dropped (a tracker's identity switch, a flipped heading).
    bool restarted = false;
    /// The jitter gate held the memory back: `points` is this sweep's alone.
    bool jitter_gated = false;
    /// The track is parked in the fixed frame: the memory is registered there.
    bool parked = false;
  };
  /// Adds one sweep's points of `track_id` (any frame in which `box` is given; finite, as the
  /// caller has checked) and returns what the track has seen. A stamp earlier than the track's
  /// latest (a bag looped, a clock reset) starts the track afresh. `box` must be usable().
  /// `to_fixed`, when given, maps the frame of `points` into a frame fixed in the world at this
  /// sweep (see max_parked_speed_mps); without it every track is registered by its boxes.
  Result accumulate(std::int64_t track_id, const PointCloud& points, const OrientedBox& box,
                    double stamp_s, const Eigen::Isometry3d* to_fixed = nullptr);
  /// Forgets every track.
  void clear();
  std::size_t trackCount() const;

 private:
  using Voxel = std::tuple<std::int64_t, std::int64_t, std::int64_t>;
  struct BoxSample {
    double stamp_s;
    Eigen::Vector3d center;
    double yaw;
    std::optional<Eigen::Vector3d> fixed_center;  ///< in the fixed frame, when one was given
  };
  struct Memory {
    std::uint64_t last_use = 0;
    double latest_stamp_s = 0;
    std::map<double, int> sweeps;  ///< stamps of the sweeps with points kept, and their counts
    std::map<Voxel, std::pair<Eigen::Vector3d, double>> voxels;  ///< box frame point and stamp
    OrientedBox latest_box;       ///< of the latest sweep (when `sweeps` is not empty)
    std::deque<BoxSample> boxes;  ///< the latest boxes, for the jitter gate (at most 12)
    bool in_fixed_frame = false;  ///< `voxels` hold fixed-frame points (a parked track)
  };
  /// Whether the track's remembered boxes (all with a fixed-frame centre) moved slower than
  /// max_parked_speed_mps.
  bool parked(const Memory& memory) const;
  /// Moves the memory into the fixed frame (`into_fixed`) or into the box frame, through this
  /// sweep's box and transform, so that a track that parks or drives off keeps what it saw.
  void reregister(Memory& memory, const OrientedBox& box, const Eigen::Isometry3d& to_fixed,
                  bool into_fixed) const;
  /// Appends the sweep's box to the memory's latest boxes (the last 12 within the window).
  void rememberBox(Memory& memory, const OrientedBox& box, double stamp_s,
                   const Eigen::Isometry3d* to_fixed) const;
  /// Whether the track's latest boxes jitter beyond max_box_jitter_m or _deg (the jitter gate).
  bool jittery(const Memory& memory) const;
  /// Whether `box` at `stamp_s` can be the car of `memory`'s latest box (the identity check).
  bool sameCar(const Memory& memory, const OrientedBox& box, double stamp_s) const;
  Voxel voxelOf(const Eigen::Vector3d& box_point) const;
  /// Drops points older than the window, then the oldest while more than max_points are kept.
  void trim(Memory& memory, double stamp_s) const;
  Memory& memoryOf(std::int64_t track_id, double stamp_s);

  TrackAccumulationConfig config_;
  mutable std::mutex mutex_;  ///< guards tracks_ and counter_
  std::map<std::int64_t, Memory> tracks_;
  std::uint64_t counter_ = 0;
};

}  // namespace lidar_completion

#pragma once
/// Track ids and steadier boxes for detections that come without them: the cluster segmenter's
/// boxes on a live stack without a tracker (launch/robot.launch). With ids, the completion node
/// can accumulate a car's sweeps (core/track_accumulator.h), report its Consistency and refresh
/// its MMD per track, as it does for a tracker's objects.
///
/// Each track is a constant-velocity alpha-beta filter on the box centre and a smoothing filter
/// on its heading and extents. A detection joins the track whose predicted centre is nearest
/// (greedy, nearest pair first, within max_distance); a detection no track takes starts one. A
/// cluster's box cannot tell front from back, so a detection's heading is read modulo 180
/// degrees against its track's: the track keeps the heading it started with, end for end.
#include <cstdint>
#include <optional>
#include <vector>

#include "lidar_completion/core/canonical_frame.h"

namespace lidar_completion {

struct BoxTrackerConfig {
  /// Metres in xy: a detection joins a track only if its centre lies this close to the track's
  /// predicted centre. A cluster box moves by up to about a metre between sweeps as its seen
  /// part changes; parked cars stand about 7 m apart (centre to centre).
  double max_distance = 2.0;
  /// Seconds a track is kept (predicted on) without a detection; then it is forgotten, and a
  /// car seen again later gets a new id.
  double max_coast_s = 0.5;
  /// The alpha-beta filter's gains: the share of a detection's offset from the predicted
  /// centre taken into the centre, and (divided by the time step) into the velocity. 1 and 0:
  /// no smoothing.
  double position_gain = 0.5;
  double velocity_gain = 0.2;
  /// Shares of a detection's heading residual (modulo 180 degrees) and extent differences taken
  /// into the track's heading and extents. 1: no smoothing.
  double heading_gain = 0.5;
  double size_gain = 0.3;
  /// Degrees: a detection whose heading lies farther than this from its track's (modulo 180) is
  /// taken for its centre only, since its length probably ran across the car; after
  /// `heading_misses` such detections in a row the track takes the detection's heading and
  /// extents instead (its own were wrong: a far car's first box).
  double max_heading_residual_deg = 30;
  std::size_t heading_misses = 3;
  /// Tracks kept at most (the least recently seen forgotten first).
  std::size_t max_tracks = 256;
  /// Throws std::invalid_argument ("<key> must be ..., got <value>") on a bad value.
  void validate() const;
};

struct TrackedBox {
  std::int64_t track_id = -1;  ///< -1: the detection's box was not usable(), not tracked
  OrientedBox box;             ///< the track's filtered box (the detection's when not tracked)
  std::size_t hits = 0;        ///< detections of the track so far, this one included
  /// The track's estimated velocity (m/s, the boxes' frame); zero on its first detection.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

/// Not thread-safe: one caller (the segmenter's callback) owns it.
class BoxTracker {
 public:
  explicit BoxTracker(BoxTrackerConfig config = {});
  /// One sweep's detections, all boxes given in one frame for every call (metres, a frame fixed
  /// in the world for a moving robot, or the sensor's: a straight drive at constant speed is
  /// constant velocity there too), at `stamp_s`. Returns one TrackedBox per detection, in
  /// order. A stamp earlier than the previous call's (a bag looped, a clock reset) forgets every
  /// track first; ids keep increasing.
  std::vector<TrackedBox> update(const std::vector<OrientedBox>& detections, double stamp_s);
  void clear();
  std::size_t trackCount() const { return tracks_.size(); }

 private:
  struct Track {
    std::int64_t id = -1;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    double yaw = 0, length = 1, width = 1, height = 1;
    double stamp_s = 0;  ///< of the latest detection
    std::size_t hits = 0;
    std::size_t heading_misses = 0;  ///< detections in a row turned beyond the residual bound
  };
  /// (track index, detection index) pairs, nearest first, each index at most once.
  std::vector<std::pair<std::size_t, std::size_t>> associate(
      const std::vector<OrientedBox>& detections, double stamp_s) const;
  void correct(Track& track, const OrientedBox& detection, double stamp_s) const;
  Track start(const OrientedBox& detection, double stamp_s);
  static OrientedBox boxOf(const Track& track);
  void forgetStale(double stamp_s);

  BoxTrackerConfig config_;
  std::vector<Track> tracks_;
  std::int64_t next_id_ = 0;
  std::optional<double> last_stamp_s_;  ///< of the latest update() since clear()
};

}  // namespace lidar_completion

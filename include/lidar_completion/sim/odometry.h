#pragma once
/// A wheel odometry's estimate of a pose (the `odom` frame a robot's stack hands its perception):
/// exact at the start, then drifting as each step's motion is integrated with a distance scale
/// error and a heading that drifts at a constant rate; as an option with a localiser's jitter on
/// top (a GNSS/INS pose such as KITTI's OXTS: an absolute error, independent per pose, never
/// integrated). Used by `track-eval --odometry-*` to ask how much error the fixed-frame paths
/// (tracking in odom, parked cars remembered in odom) take.

#include <cstdint>
#include <optional>
#include <random>

#include <Eigen/Geometry>

namespace lidar_completion {

struct OdometryErrorConfig {
  /// The reported distance over the true one, minus 1 (a wheel radius 1% too large: 0.01).
  double scale_error = 0.0;
  /// Degrees per second the reported heading drifts about the up axis (a gyro's bias).
  double yaw_drift_deg_s = 0.0;
  /// Standard deviations of the jitter each reported pose gets: east and north each, metres, and
  /// heading, degrees (0: none, and no random numbers drawn).
  double position_jitter_m = 0.0;
  double yaw_jitter_deg = 0.0;
  std::uint64_t jitter_seed = 1;
  /// Throws std::invalid_argument ("<key> must be ..., got <value>"): |scale_error| < 0.5,
  /// |yaw_drift_deg_s| <= 10, position_jitter_m in [0, 5], yaw_jitter_deg in [0, 10], all finite.
  void validate() const;
  bool exact() const {
    return scale_error == 0.0 && yaw_drift_deg_s == 0.0 && position_jitter_m == 0.0 &&
           yaw_jitter_deg == 0.0;
  }
};

/// Feed it the true poses in stamp order; not thread-safe.
class DriftingOdometry {
 public:
  explicit DriftingOdometry(OdometryErrorConfig config);
  /// The odometry's pose for `true_pose` (any frame fixed in the world, metres) at `stamp_s`:
  /// the first call's pose is exact; each later call moves the previous odometry pose by the true
  /// step's motion in the body frame, its translation scaled by 1 + scale_error, then turns it
  /// by the heading drift of the elapsed time. A stamp going back restarts it exactly. The jitter
  /// is added to what is returned, not to what the next step integrates.
  Eigen::Isometry3d update(const Eigen::Isometry3d& true_pose, double stamp_s);

 private:
  OdometryErrorConfig config_;
  std::mt19937_64 rng_;
  Eigen::Isometry3d jittered(Eigen::Isometry3d pose);
  struct State {
    Eigen::Isometry3d true_pose, odometry_pose;
    double stamp_s;
  };
  std::optional<State> last_;
};

}  // namespace lidar_completion

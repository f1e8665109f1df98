#pragma once
/// One TF lookup for the nodes: the transform taking points of a source frame into a target
/// frame, as an Eigen isometry, checked finite.
#include <ros/time.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>

#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace lidar_completion {

/// `source` in `target` at `stamp`, waiting up to `timeout_s` seconds for TF; nullopt with the
/// reason in `error` when TF has none, or it is not finite. With `skip_unknown_frame`, a target
/// frame TF has never had is reported at once instead of waited for (a per-message lookup of an
/// optional frame, e.g. a bag without odom, must not cost every message the timeout).
inline std::optional<Eigen::Isometry3d> lookupIsometry(
    const tf2_ros::Buffer& buffer, const std::string& target, const std::string& source,
    const ros::Time& stamp, double timeout_s, bool skip_unknown_frame, std::string* error) {
  if (skip_unknown_frame && !buffer._frameExists(target)) {
    *error = "TF has no frame " + target;
    return std::nullopt;
  }
  try {
    const Eigen::Isometry3d t = tf2::transformToEigen(
        buffer.lookupTransform(target, source, stamp, ros::Duration(timeout_s)));
    if (t.matrix().allFinite())
      return t;
    *error = "the transform is not finite";
  } catch (const std::exception& e) {
    *error = e.what();
  }
  return std::nullopt;
}

}  // namespace lidar_completion

#include "lidar_completion/sim/odometry.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lidar_completion {

void OdometryErrorConfig::validate() const {
  if (!(std::isfinite(scale_error) && std::abs(scale_error) < 0.5))
    throw std::invalid_argument("scale_error must be finite and within (-0.5, 0.5), got " +
                                std::to_string(scale_error));
  if (!(std::isfinite(yaw_drift_deg_s) && std::abs(yaw_drift_deg_s) <= 10))
    throw std::invalid_argument("yaw_drift_deg_s must be finite and within [-10, 10], got " +
                                std::to_string(yaw_drift_deg_s));
}

DriftingOdometry::DriftingOdometry(OdometryErrorConfig config) : config_(config) {
  config_.validate();
}

Eigen::Isometry3d DriftingOdometry::update(const Eigen::Isometry3d& true_pose, double stamp_s) {
  if (!last_ || stamp_s < last_->stamp_s) {
    last_ = State{true_pose, true_pose, stamp_s};
    return true_pose;
  }
  Eigen::Isometry3d step = last_->true_pose.inverse() * true_pose;  // in the body frame
  step.translation() *= 1.0 + config_.scale_error;
  Eigen::Isometry3d odometry = last_->odometry_pose * step;
  const double turn = config_.yaw_drift_deg_s * M_PI / 180 * (stamp_s - last_->stamp_s);
  odometry.linear() = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()) * odometry.linear();
  last_ = State{true_pose, odometry, stamp_s};
  return odometry;
}

}  // namespace lidar_completion

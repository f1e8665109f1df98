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
  if (!(std::isfinite(position_jitter_m) && position_jitter_m >= 0 && position_jitter_m <= 5))
    throw std::invalid_argument("position_jitter_m must be finite and within [0, 5], got " +
                                std::to_string(position_jitter_m));
  if (!(std::isfinite(yaw_jitter_deg) && yaw_jitter_deg >= 0 && yaw_jitter_deg <= 10))
    throw std::invalid_argument("yaw_jitter_deg must be finite and within [0, 10], got " +
                                std::to_string(yaw_jitter_deg));
}

DriftingOdometry::DriftingOdometry(OdometryErrorConfig config)
    : config_(config), rng_(config.jitter_seed) {
  config_.validate();
}

Eigen::Isometry3d DriftingOdometry::jittered(Eigen::Isometry3d pose) {
  if (config_.position_jitter_m == 0.0 && config_.yaw_jitter_deg == 0.0)
    return pose;
  std::normal_distribution<double> normal(0.0, 1.0);
  pose.translation().x() += config_.position_jitter_m * normal(rng_);
  pose.translation().y() += config_.position_jitter_m * normal(rng_);
  const double turn = config_.yaw_jitter_deg * M_PI / 180 * normal(rng_);
  pose.linear() = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()) * pose.linear();
  return pose;
}

Eigen::Isometry3d DriftingOdometry::update(const Eigen::Isometry3d& true_pose, double stamp_s) {
  if (!last_ || stamp_s < last_->stamp_s) {
    last_ = State{true_pose, true_pose, stamp_s};
    return jittered(true_pose);
  }
  Eigen::Isometry3d step = last_->true_pose.inverse() * true_pose;  // in the body frame
  step.translation() *= 1.0 + config_.scale_error;
  Eigen::Isometry3d odometry = last_->odometry_pose * step;
  const double turn = config_.yaw_drift_deg_s * M_PI / 180 * (stamp_s - last_->stamp_s);
  odometry.linear() = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()) * odometry.linear();
  last_ = State{true_pose, odometry, stamp_s};
  return jittered(odometry);
}

}  // namespace lidar_completion

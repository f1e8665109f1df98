#include "lidar_completion/core/box_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

namespace lidar_completion {
namespace {

/// No road vehicle closes on the sensor faster; a cap keeps a velocity estimated from two
/// detections a millisecond apart from throwing the track's prediction across the street.
constexpr double kMaxSpeedMps = 100.0;
/// Shorter steps than this update the position only (a repeated or near-repeated stamp).
constexpr double kMinVelocityStepS = 1e-3;

double wrapTurn(double a) {
  return std::remainder(a, 2.0 * M_PI);  // (-pi, pi]
}

/// a - b modulo 180 degrees, in [-pi/2, pi/2].
double halfTurnResidual(double a, double b) {
  return std::remainder(a - b, M_PI);
}

}  // namespace

void BoxTrackerConfig::validate() const {
  auto check = [](bool ok, const char* key, const char* what, double v) {
    if (!ok)
      throw std::invalid_argument(std::string(key) + " must be " + what + ", got " +
                                  std::to_string(v));
  };
  auto positive = [&](double v, const char* key) {
    check(std::isfinite(v) && v > 0, key, "finite and > 0", v);
  };
  auto gain = [&](double v, const char* key) { check(v > 0 && v <= 1, key, "in (0, 1]", v); };
  positive(max_distance, "max_distance");
  positive(max_coast_s, "max_coast_s");
  gain(position_gain, "position_gain");
  check(velocity_gain >= 0 && velocity_gain <= 1, "velocity_gain", "in [0, 1]", velocity_gain);
  gain(heading_gain, "heading_gain");
  gain(size_gain, "size_gain");
  check(max_heading_residual_deg >= 0 && max_heading_residual_deg <= 90, "max_heading_residual_deg",
        "in [0, 90]", max_heading_residual_deg);
  check(max_tracks >= 1, "max_tracks", ">= 1", static_cast<double>(max_tracks));
  check(heading_misses >= 1, "heading_misses", ">= 1", static_cast<double>(heading_misses));
}

BoxTracker::BoxTracker(BoxTrackerConfig config) : config_(config) {
  config_.validate();
}

void BoxTracker::clear() {
  tracks_.clear();
  last_stamp_s_.reset();
}

void BoxTracker::forgetStale(double stamp_s) {
  tracks_.erase(
      std::remove_if(tracks_.begin(), tracks_.end(),
                     [&](const Track& t) { return stamp_s - t.stamp_s > config_.max_coast_s; }),
      tracks_.end());
}

std::vector<std::pair<std::size_t, std::size_t>> BoxTracker::associate(
    const std::vector<OrientedBox>& detections, double stamp_s) const {
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const Track& track = tracks_[t];
    const Eigen::Vector3d predicted = track.center + track.velocity * (stamp_s - track.stamp_s);
    for (std::size_t d = 0; d < detections.size(); ++d) {
      if (!detections[d].usable())
        continue;
      const double distance = (detections[d].center - predicted).head<2>().norm();
      if (distance <= config_.max_distance)
        candidates.emplace_back(distance, t, d);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> track_taken(tracks_.size(), false), detection_taken(detections.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const auto& [distance, t, d] : candidates) {
    if (track_taken[t] || detection_taken[d])
      continue;
    track_taken[t] = detection_taken[d] = true;
    pairs.emplace_back(t, d);
  }
  return pairs;
}

void BoxTracker::correct(Track& track, const OrientedBox& detection, double stamp_s) const {
  const double dt = stamp_s - track.stamp_s;
  const Eigen::Vector3d predicted = track.center + track.velocity * dt;
  const Eigen::Vector3d residual = detection.center - predicted;
  if (dt >= kMinVelocityStepS) {
    if (track.hits == 1)  // two detections: the first velocity estimate is their difference
      track.velocity = (detection.center - track.center) / dt;
    else
      track.velocity += config_.velocity_gain / dt * residual;
    const double speed = track.velocity.norm();
    if (speed > kMaxSpeedMps)
      track.velocity *= kMaxSpeedMps / speed;
  }
  track.center = predicted + config_.position_gain * residual;
  const double turn = halfTurnResidual(detection.yaw, track.yaw);
  const bool turned = std::fabs(turn) > config_.max_heading_residual_deg * M_PI / 180.0;
  track.heading_misses = turned ? track.heading_misses + 1 : 0;
  if (track.heading_misses >= config_.heading_misses) {  // the track's heading was the outlier
    track.yaw = wrapTurn(track.yaw + turn);
    track.length = detection.length;
    track.width = detection.width;
    track.height = detection.height;
    track.heading_misses = 0;
  } else if (!turned) {
    track.yaw = wrapTurn(track.yaw + config_.heading_gain * turn);
    track.length += config_.size_gain * (detection.length - track.length);
    track.width += config_.size_gain * (detection.width - track.width);
    track.height += config_.size_gain * (detection.height - track.height);
  }
  track.stamp_s = stamp_s;
  ++track.hits;
}

BoxTracker::Track BoxTracker::start(const OrientedBox& detection, double stamp_s) {
  if (tracks_.size() >= config_.max_tracks) {
    tracks_.erase(std::min_element(tracks_.begin(), tracks_.end(),
                                   [](auto& a, auto& b) { return a.stamp_s < b.stamp_s; }));
  }
  Track track;
  track.id = next_id_++;
  track.center = detection.center;
  track.yaw = wrapTurn(detection.yaw);
  track.length = detection.length;
  track.width = detection.width;
  track.height = detection.height;
  track.stamp_s = stamp_s;
  track.hits = 1;
  return track;
}

OrientedBox BoxTracker::boxOf(const Track& track) {
  OrientedBox box;
  box.center = track.center;
  box.yaw = track.yaw;
  box.length = track.length;
  box.width = track.width;
  box.height = track.height;
  return box;
}

std::vector<TrackedBox> BoxTracker::update(const std::vector<OrientedBox>& detections,
                                           double stamp_s) {
  if (last_stamp_s_ && stamp_s < *last_stamp_s_)
    tracks_.clear();  // time went back: no track's prediction means anything now
  last_stamp_s_ = stamp_s;
  forgetStale(stamp_s);
  std::vector<TrackedBox> out(detections.size());
  std::vector<bool> matched(detections.size(), false);
  for (const auto& [t, d] : associate(detections, stamp_s)) {
    Track& track = tracks_[t];
    correct(track, detections[d], stamp_s);
    out[d] = {track.id, boxOf(track), track.hits, track.velocity};
    matched[d] = true;
  }
  for (std::size_t d = 0; d < detections.size(); ++d) {
    if (matched[d])
      continue;
    out[d].box = detections[d];
    if (!detections[d].usable())
      continue;
    tracks_.push_back(start(detections[d], stamp_s));
    out[d] = {tracks_.back().id, boxOf(tracks_.back()), 1, Eigen::Vector3d::Zero()};
  }
  return out;
}

}  // namespace lidar_completion

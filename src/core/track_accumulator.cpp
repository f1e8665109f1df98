#include "lidar_completion/core/track_accumulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

namespace lidar_completion {

void TrackAccumulationConfig::validate() const {
  auto positive = [](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0))
      throw std::invalid_argument(std::string(key) + " must be finite and > 0, got " +
                                  std::to_string(v));
  };
  positive(voxel_size, "voxel_size");
  positive(window_s, "window_s");
  if (max_points < 1)
    throw std::invalid_argument("max_points must be >= 1, got 0");
  if (max_tracks < 1)
    throw std::invalid_argument("max_tracks must be >= 1, got 0");
  positive(max_size_change, "max_size_change");
  positive(max_heading_change_deg, "max_heading_change_deg");
  positive(max_speed_mps, "max_speed_mps");
  auto nonNegative = [](double v, const char* key) {
    if (!(std::isfinite(v) && v >= 0))
      throw std::invalid_argument(std::string(key) + " must be finite and >= 0 (0: off), got " +
                                  std::to_string(v));
  };
  nonNegative(max_box_jitter_m, "max_box_jitter_m");
  nonNegative(max_box_jitter_deg, "max_box_jitter_deg");
  nonNegative(max_parked_speed_mps, "max_parked_speed_mps");
}

bool TrackAccumulationConfig::operator==(const TrackAccumulationConfig& o) const {
  return enabled == o.enabled && voxel_size == o.voxel_size && window_s == o.window_s &&
         max_points == o.max_points && max_tracks == o.max_tracks &&
         max_size_change == o.max_size_change &&
         max_heading_change_deg == o.max_heading_change_deg && max_speed_mps == o.max_speed_mps &&
         max_box_jitter_m == o.max_box_jitter_m && max_box_jitter_deg == o.max_box_jitter_deg &&
         max_parked_speed_mps == o.max_parked_speed_mps && parked_only == o.parked_only;
}

TrackAccumulator::TrackAccumulator(TrackAccumulationConfig config) : config_(config) {
  config_.validate();
}

TrackAccumulator::Voxel TrackAccumulator::voxelOf(const Eigen::Vector3d& q) const {
  // Clamped so that a point far outside any car cannot overflow the cast.
  auto cell = [this](double v) {
    return static_cast<std::int64_t>(std::floor(std::clamp(v / config_.voxel_size, -1e15, 1e15)));
  };
  return {cell(q.x()), cell(q.y()), cell(q.z())};
}

TrackAccumulator::Memory& TrackAccumulator::memoryOf(std::int64_t track_id, double stamp_s) {
  // Tracks not seen within the window hold nothing the next sweep would use: forgotten, so that
  // the memory is bounded by the tracks in view, not by every track since the start.
  for (auto stale = tracks_.begin(); stale != tracks_.end();) {
    if (stale->first != track_id && stale->second.latest_stamp_s < stamp_s - config_.window_s)
      stale = tracks_.erase(stale);
    else
      ++stale;
  }
  auto it = tracks_.find(track_id);
  if (it == tracks_.end()) {
    if (tracks_.size() >= config_.max_tracks) {
      auto oldest = std::min_element(tracks_.begin(), tracks_.end(), [](auto& a, auto& b) {
        return a.second.last_use < b.second.last_use;
      });
      tracks_.erase(oldest);
    }
    it = tracks_.emplace(track_id, Memory{}).first;
  } else if (stamp_s < it->second.latest_stamp_s) {
    it->second = Memory{};  // time went back: what was remembered is not this track's past
  }
  it->second.last_use = ++counter_;
  return it->second;
}

bool TrackAccumulator::sameCar(const Memory& m, const OrientedBox& box, double stamp_s) const {
  if (m.sweeps.empty())
    return true;  // nothing remembered to mistake
  const OrientedBox& last = m.latest_box;
  auto sizeChanged = [this](double before, double now) {
    return std::abs(now - before) > config_.max_size_change * before;
  };
  if (sizeChanged(last.length, box.length) || sizeChanged(last.width, box.width) ||
      sizeChanged(last.height, box.height))
    return false;
  const double turn = std::abs(std::remainder(box.yaw - last.yaw, 2 * M_PI));
  if (turn > config_.max_heading_change_deg * M_PI / 180)
    return false;
  const double seconds = stamp_s - m.latest_stamp_s;
  return (box.center - last.center).norm() <= 1.0 + config_.max_speed_mps * seconds;
}

bool TrackAccumulator::jittery(const Memory& m) const {
  // Each box against the straight line through the two before it: smooth motion leaves
  // ~a dt^2 (millimetres at 10 Hz), independent noise of deviation s leaves s sqrt(1 + (1 + r)^2
  // + r^2) per axis, r the ratio of the two time steps.
  constexpr std::size_t kMinResiduals = 4;  // fewer: too noisy an estimate to hold back on
  if (m.boxes.size() < kMinResiduals + 2)
    return false;
  double centre = 0, heading = 0;
  for (std::size_t k = 2; k < m.boxes.size(); ++k) {
    const BoxSample &a = m.boxes[k - 2], &b = m.boxes[k - 1], &c = m.boxes[k];
    const double r = (c.stamp_s - b.stamp_s) / std::max(b.stamp_s - a.stamp_s, 1e-6);
    const double gain = 1 + (1 + r) * (1 + r) + r * r;
    const Eigen::Vector3d predicted = b.center + r * (b.center - a.center);
    centre += (c.center - predicted).head<2>().squaredNorm() / (2 * gain);
    const double turn_ab = std::remainder(b.yaw - a.yaw, 2 * M_PI);
    const double turn_bc = std::remainder(c.yaw - b.yaw, 2 * M_PI);
    heading += std::pow(turn_bc - r * turn_ab, 2) / gain;
  }
  const double n = static_cast<double>(m.boxes.size() - 2);
  const bool centre_jitters =
      config_.max_box_jitter_m > 0 && std::sqrt(centre / n) > config_.max_box_jitter_m;
  const bool heading_jitters = config_.max_box_jitter_deg > 0 &&
                               std::sqrt(heading / n) > config_.max_box_jitter_deg * M_PI / 180;
  return centre_jitters || heading_jitters;
}

void TrackAccumulator::reregister(Memory& m, const OrientedBox& box,
                                  const Eigen::Isometry3d& to_fixed, bool into_fixed) const {
  const Eigen::Isometry3d from_fixed = to_fixed.inverse();
  std::map<Voxel, std::pair<Eigen::Vector3d, double>> moved;
  for (const auto& [voxel, entry] : m.voxels) {
    const Eigen::Vector3d q = into_fixed ? Eigen::Vector3d(to_fixed * box.fromBox(entry.first))
                                         : box.toBox(from_fixed * entry.first);
    auto [it, inserted] = moved.try_emplace(voxelOf(q), q, entry.second);
    if (inserted)
      continue;
    double dropped = entry.second;  // two points in one cube: the newer stays
    if (entry.second > it->second.second) {
      dropped = it->second.second;
      it->second = {q, entry.second};
    }
    if (--m.sweeps[dropped] == 0)
      m.sweeps.erase(dropped);
  }
  m.voxels = std::move(moved);
  m.in_fixed_frame = into_fixed;
}

void TrackAccumulator::rememberBox(Memory& m, const OrientedBox& box, double stamp_s,
                                   const Eigen::Isometry3d* to_fixed) const {
  std::optional<Eigen::Vector3d> fixed_center;
  if (to_fixed)
    fixed_center = *to_fixed * box.center;
  m.boxes.push_back({stamp_s, box.center, box.yaw, fixed_center});
  while (m.boxes.size() > 12 || m.boxes.front().stamp_s < stamp_s - config_.window_s)
    m.boxes.pop_front();
}

bool TrackAccumulator::parked(const Memory& m) const {
  constexpr std::size_t kMinBoxes = 3;
  if (config_.max_parked_speed_mps <= 0 || m.boxes.size() < kMinBoxes)
    return false;
  for (const auto& b : m.boxes)
    if (!b.fixed_center)
      return false;
  const BoxSample &first = m.boxes.front(), &last = m.boxes.back();
  const double seconds = last.stamp_s - first.stamp_s;
  if (seconds <= 0)
    return false;
  const double moved = (*last.fixed_center - *first.fixed_center).head<2>().norm();
  return moved < config_.max_parked_speed_mps * seconds;
}

void TrackAccumulator::trim(Memory& m, double stamp_s) const {
  const double oldest_kept = stamp_s - config_.window_s;
  std::size_t excess = 0;
  double cut = -std::numeric_limits<double>::infinity();  // sweeps before it go whole
  std::size_t kept = m.voxels.size();
  for (const auto& [stamp, count] : m.sweeps) {
    if (stamp >= oldest_kept && kept <= config_.max_points)
      break;
    if (stamp >= oldest_kept && kept - static_cast<std::size_t>(count) < config_.max_points) {
      excess = kept - config_.max_points;  // part of this sweep goes
      cut = stamp;
      break;
    }
    kept -= static_cast<std::size_t>(count);
    cut = std::nextafter(stamp, std::numeric_limits<double>::infinity());
  }
  for (auto it = m.voxels.begin(); it != m.voxels.end();) {
    const double stamp = it->second.second;
    bool drop = stamp < cut;
    if (!drop && stamp == cut && excess > 0) {
      drop = true;
      --excess;
    }
    if (!drop) {
      ++it;
      continue;
    }
    if (--m.sweeps[stamp] == 0)
      m.sweeps.erase(stamp);
    it = m.voxels.erase(it);
  }
}

TrackAccumulator::Result TrackAccumulator::accumulate(std::int64_t track_id,
                                                      const PointCloud& points,
                                                      const OrientedBox& box, double stamp_s,
                                                      const Eigen::Isometry3d* to_fixed) {
  std::lock_guard<std::mutex> lock(mutex_);
  Memory& m = memoryOf(track_id, stamp_s);
  Result r;
  if (!sameCar(m, box, stamp_s)) {
    const std::uint64_t use = m.last_use;
    m = Memory{};  // another car under this id: what was remembered is not its past
    m.last_use = use;
    r.restarted = true;
  }
  rememberBox(m, box, stamp_s, to_fixed);
  r.parked = to_fixed && parked(m);
  if (r.parked != m.in_fixed_frame) {  // remembered in the other frame
    // parked_only: the boxes are not trusted to register a memory, so none is moved by one.
    if (to_fixed && !config_.parked_only) {
      reregister(m, box, *to_fixed, r.parked);
    } else {  // not moved: starts afresh in the frame it is now in
      m.voxels.clear();
      m.sweeps.clear();
      m.in_fixed_frame = r.parked;
    }
  }
  r.jitter_gated = !r.parked && jittery(m);
  trim(m, stamp_s);
  // A parked track's memory lives in the fixed frame, a moving one's in its box frame.
  const Eigen::Isometry3d from_fixed = r.parked ? to_fixed->inverse() : Eigen::Isometry3d();
  auto toMemory = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return r.parked ? Eigen::Vector3d(*to_fixed * p) : box.toBox(p);
  };
  auto fromMemory = [&](const Eigen::Vector3d& q) -> Eigen::Vector3d {
    return r.parked ? Eigen::Vector3d(from_fixed * q) : box.fromBox(q);
  };
  std::vector<std::pair<Voxel, Eigen::Vector3d>> in_memory;
  in_memory.reserve(points.size());
  std::set<Voxel> occupied;
  for (const auto& p : points) {
    const Eigen::Vector3d q = toMemory(p);
    in_memory.emplace_back(voxelOf(q), q);
    occupied.insert(in_memory.back().first);
  }
  r.points = points;
  std::set<double> contributing{stamp_s};
  const bool held_back = r.jitter_gated || (config_.parked_only && !r.parked);
  for (const auto& [voxel, entry] : m.voxels) {
    if (held_back || occupied.count(voxel))
      continue;
    r.points.push_back(fromMemory(entry.first));
    contributing.insert(entry.second);
  }
  r.sweeps = contributing.size();
  for (const auto& [voxel, q] : in_memory) {
    auto [it, inserted] = m.voxels.try_emplace(voxel, q, stamp_s);
    if (!inserted) {
      const double old = it->second.second;
      if (--m.sweeps[old] == 0)
        m.sweeps.erase(old);
      it->second = {q, stamp_s};
    }
    ++m.sweeps[stamp_s];
  }
  m.latest_stamp_s = stamp_s;
  m.latest_box = box;
  trim(m, stamp_s);
  return r;
}

void TrackAccumulator::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  tracks_.clear();
}

std::size_t TrackAccumulator::trackCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tracks_.size();
}

}  // namespace lidar_completion

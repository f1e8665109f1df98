#include "lidar_completion/core/track_accumulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include "lidar_completion/core/nearest_neighbor.h"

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

namespace {

/// A move in the box's ground plane: p -> R(yaw) p + (x, y), z unchanged.
struct PlanarMove {
  double x = 0, y = 0, yaw = 0;
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y, p.z()};
  }
  Eigen::Vector3d invert(const Eigen::Vector3d& q) const {
    const double c = std::cos(yaw), s = std::sin(yaw), dx = q.x() - x, dy = q.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy, q.z()};
  }
};

/// The planar move of `from` that best fits `to` (pairs by index; least squares, 2-D Procrustes).
PlanarMove fitPlanar(const std::vector<Eigen::Vector3d>& from,
                     const std::vector<Eigen::Vector3d>& to) {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    a += from[i].head<2>();
    b += to[i].head<2>();
  }
  a /= static_cast<double>(from.size());
  b /= static_cast<double>(from.size());
  double dot = 0, cross = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector2d p = from[i].head<2>() - a, q = to[i].head<2>() - b;
    dot += p.dot(q);
    cross += p.x() * q.y() - p.y() * q.x();
  }
  PlanarMove m;
  m.yaw = std::atan2(cross, dot);
  const double c = std::cos(m.yaw), s = std::sin(m.yaw);
  m.x = b.x() - (c * a.x() - s * a.y());
  m.y = b.y() - (s * a.x() + c * a.y());
  return m;
}

/// ICP of `memory` onto `sweep` (both in the box frame); nullopt when too few points pair up or
/// the move is implausibly large for a jittering box.
std::optional<PlanarMove> alignMemory(const PointCloud& memory,
                                      const std::vector<Eigen::Vector3d>& sweep, double max_pair) {
  constexpr std::size_t kMinPairs = 10;
  if (memory.size() < kMinPairs || sweep.size() < kMinPairs)
    return std::nullopt;
  const KdTree<double> tree(view(memory));
  PlanarMove move;
  std::vector<Eigen::Vector3d> from, to;
  for (int iteration = 0; iteration < 15; ++iteration) {
    from.clear();
    to.clear();
    for (const auto& s : sweep) {
      const Eigen::Vector3d q = move.invert(s);  // the sweep point in the memory's frame
      std::int64_t index = 0;
      double squared = 0;
      tree.nearest(q.data(), &index, &squared);
      if (squared <= max_pair * max_pair) {
        from.push_back(memory[static_cast<std::size_t>(index)]);
        to.push_back(s);
      }
    }
    if (from.size() < kMinPairs)
      return std::nullopt;
    const PlanarMove next = fitPlanar(from, to);
    const bool settled = std::abs(next.x - move.x) < 1e-4 && std::abs(next.y - move.y) < 1e-4 &&
                         std::abs(next.yaw - move.yaw) < 1e-5;
    move = next;
    if (settled)
      break;
  }
  if (std::hypot(move.x, move.y) > 0.5 || std::abs(move.yaw) > 10.0 * M_PI / 180.0)
    return std::nullopt;
  return move;
}

}  // namespace

void TrackAccumulator::registerMemory(Memory& m, const std::vector<Eigen::Vector3d>& sweep) const {
  PointCloud memory;
  memory.reserve(m.voxels.size());
  for (const auto& [voxel, entry] : m.voxels)
    memory.push_back(entry.first);
  const auto move = alignMemory(memory, sweep, 2 * config_.voxel_size);
  if (!move)
    return;
  decltype(m.voxels) moved;
  for (const auto& [voxel, entry] : m.voxels) {
    const Eigen::Vector3d q = move->apply(entry.first);
    auto [it, inserted] = moved.try_emplace(voxelOf(q), q, entry.second);
    if (!inserted) {  // two points now share a voxel: the newer stays
      const double dropped = std::min(it->second.second, entry.second);
      if (entry.second > it->second.second)
        it->second = {q, entry.second};
      if (--m.sweeps[dropped] == 0)
        m.sweeps.erase(dropped);
    }
  }
  m.voxels = std::move(moved);
}

TrackAccumulator::Result TrackAccumulator::accumulate(std::int64_t track_id,
                                                      const PointCloud& points,
                                                      const OrientedBox& box, double stamp_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  Memory& m = memoryOf(track_id, stamp_s);
  trim(m, stamp_s);
  std::vector<std::pair<Voxel, Eigen::Vector3d>> in_box;
  in_box.reserve(points.size());
  std::set<Voxel> occupied;
  for (const auto& p : points) {
    const Eigen::Vector3d q = box.toBox(p);
    in_box.emplace_back(voxelOf(q), q);
    occupied.insert(in_box.back().first);
  }
  if (config_.register_sweeps) {
    // At most ~512 of a dense sweep's points pair up: enough for three parameters, and a close
    // car's 20,000 would cost more than the network.
    const std::size_t stride = std::max<std::size_t>(1, in_box.size() / 512);
    std::vector<Eigen::Vector3d> sweep;
    for (std::size_t i = 0; i < in_box.size(); i += stride)
      sweep.push_back(in_box[i].second);
    registerMemory(m, sweep);
  }
  Result r;
  r.points = points;
  std::set<double> contributing{stamp_s};
  for (const auto& [voxel, entry] : m.voxels) {
    if (occupied.count(voxel))
      continue;
    r.points.push_back(box.fromBox(entry.first));
    contributing.insert(entry.second);
  }
  r.sweeps = contributing.size();
  for (const auto& [voxel, q] : in_box) {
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

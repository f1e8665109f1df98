#include "lidar_completion/core/vehicle_box.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace lidar_completion {
namespace {

constexpr double kDegree = M_PI / 180;

std::vector<Eigen::Vector2d> groundProjection(const PointCloud& points, std::size_t at_most) {
  const std::size_t step = std::max<std::size_t>(1, (points.size() + at_most - 1) / at_most);
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(points.size() / step + 1);
  for (std::size_t i = 0; i < points.size(); i += step)
    xy.push_back(points[i].head<2>());
  return xy;
}

/// Each point's distance to the edge of its axis's rectangle side the points lie closer to as a
/// whole (the visible edge), for projections c onto one axis.
std::vector<double> distanceToCloserEdge(const std::vector<double>& c) {
  const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
  double to_lo = 0, to_hi = 0;
  for (double v : c) {
    to_lo += (v - *lo) * (v - *lo);
    to_hi += (*hi - v) * (*hi - v);
  }
  std::vector<double> d(c.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    d[i] = to_lo <= to_hi ? c[i] - *lo : *hi - c[i];
  return d;
}

/// Zhang et al.'s closeness: sum over points of 1 / max(distance to the nearer visible edge, d0).
/// min_distance: the paper's d0 (m), so that on-edge points do not blow up.
double closeness(const std::vector<Eigen::Vector2d>& xy, double yaw, double min_distance) {
  const Eigen::Vector2d e1(std::cos(yaw), std::sin(yaw)), e2(-e1.y(), e1.x());
  std::vector<double> c1(xy.size()), c2(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) {
    c1[i] = xy[i].dot(e1);
    c2[i] = xy[i].dot(e2);
  }
  const std::vector<double> d1 = distanceToCloserEdge(c1), d2 = distanceToCloserEdge(c2);
  double score = 0;
  for (std::size_t i = 0; i < xy.size(); ++i)
    score += 1.0 / std::max(std::min(d1[i], d2[i]), min_distance);
  return score;
}

/// One axis of the box: the visible interval of the points' projections and the sensor's.
struct Extent {
  double lo, hi, sensor;
  double size() const { return hi - lo; }
  /// Grows to `prior` from its lo end (`from_lo`) or its hi end, that end moved out by half the
  /// margin a length seen whole gets.
  void growFrom(bool from_lo, double prior, double margin) {
    if (from_lo) {
      lo -= margin / 2;
      hi = lo + prior;
    } else {
      hi += margin / 2;
      lo = hi - prior;
    }
  }
  /// Grows an extent shorter than min_seen to `prior`, one seen whole by `margin`: away from the
  /// sensor (the hidden side) when `away`, else about its middle.
  void grow(double min_seen, double prior, double margin, bool away) {
    if (size() >= min_seen)
      prior = size() + margin;
    if (away && sensor <= lo) {
      hi = lo + prior;
    } else if (away && sensor >= hi) {
      lo = hi - prior;
    } else {  // no side is known to be hidden
      const double mid = (lo + hi) / 2;
      lo = mid - prior / 2;
      hi = mid + prior / 2;
    }
  }
};

Extent extentAlong(const PointCloud& points, const Eigen::Vector2d& axis,
                   const Eigen::Vector2d& sensor) {
  Extent e{1e300, -1e300, sensor.dot(axis)};
  for (const auto& p : points) {
    const double v = p.head<2>().dot(axis);
    e.lo = std::min(e.lo, v);
    e.hi = std::max(e.hi, v);
  }
  return e;
}

/// Which ends of `length` the car cannot continue past: the sensor saw past a probe beyond each,
/// on the seen flank's line (the width's side nearer the sensor).
struct OpenEnds {
  bool lo = false, hi = false;
};
OpenEnds openEnds(const Extent& length, const Extent& width, const Eigen::Vector2d& along,
                  const Eigen::Vector2d& across, const FreeSpace& free_space,
                  const VehicleBoxConfig& config) {
  const double flank = width.sensor <= width.lo   ? width.lo
                       : width.sensor >= width.hi ? width.hi
                                                  : (width.lo + width.hi) / 2;
  auto probe = [&](double u) { return Eigen::Vector2d(along * u + across * flank); };
  const double d = config.end_probe_distance, margin = config.free_space_margin;
  return {free_space.seenPast(probe(length.lo - d), margin),
          free_space.seenPast(probe(length.hi + d), margin)};
}

/// The length grown by config (fitVehicleBox's rule), asking free_space where it may continue.
void growLength(Extent& length, const Extent& width, const Eigen::Vector2d& along,
                const Eigen::Vector2d& across, const VehicleBoxConfig& config,
                const FreeSpace* free_space) {
  const bool short_length = length.size() < config.min_seen_length;
  const double margin = config.seen_length_margin;
  if (short_length && config.occlusion_aware_length && free_space) {
    const OpenEnds open = openEnds(length, width, along, across, *free_space, config);
    if (open.lo && open.hi && length.size() >= config.min_whole_length) {
      length.grow(0, 0, margin, false);  // seen whole
      return;
    }
    if (open.lo != open.hi) {
      length.growFrom(open.lo, config.prior_length, margin);
      return;
    }
  }
  // A short length ends at the sensor's side when the end face is seen (most of the width); a
  // short stretch of flank may be any part of it, its ends hidden by what stands in front.
  length.grow(config.min_seen_length, config.prior_length, margin,
              width.size() >= config.min_end_face_width && short_length);
}

/// The points in the lowest `band` of the height from z_low to z_high (the cloud's), or all of
/// them when fewer than 10 are.
PointCloud lowestBand(const PointCloud& points, double z_low, double z_high, double band) {
  if (band >= 1)
    return points;
  const double top = z_low + band * (z_high - z_low);
  PointCloud kept;
  for (const auto& p : points) {
    if (p.z() <= top)
      kept.push_back(p);
  }
  constexpr std::size_t kFewest = 10;
  return kept.size() >= kFewest ? kept : points;
}

}  // namespace

void VehicleBoxConfig::validate() const {
  auto positive = [](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0))
      throw std::invalid_argument(std::string("vehicle box: ") + key +
                                  " must be finite and > 0, got " + std::to_string(v));
  };
  positive(prior_length, "prior_length");
  positive(prior_width, "prior_width");
  positive(min_seen_length, "min_seen_length");
  positive(min_seen_width, "min_seen_width");
  positive(max_end_view_length, "max_end_view_length");
  positive(min_end_face_width, "min_end_face_width");
  auto margin = [](double v, const char* key) {
    if (!(v >= 0 && v < 1))
      throw std::invalid_argument(std::string("vehicle box: ") + key + " must be in [0, 1), got " +
                                  std::to_string(v));
  };
  margin(seen_length_margin, "seen_length_margin");
  margin(seen_width_margin, "seen_width_margin");
  if (min_seen_length > prior_length)
    throw std::invalid_argument("vehicle box: min_seen_length must be <= prior_length");
  if (min_seen_width > prior_width)
    throw std::invalid_argument("vehicle box: min_seen_width must be <= prior_width");
  positive(min_whole_length, "min_whole_length");
  if (occlusion_aware_length && min_whole_length > min_seen_length)
    throw std::invalid_argument("vehicle box: min_whole_length must be <= min_seen_length, got " +
                                std::to_string(min_whole_length));
  positive(end_probe_distance, "end_probe_distance");
  positive(free_space_margin, "free_space_margin");
  if (end_probe_distance >= 2 || free_space_margin >= 2)
    throw std::invalid_argument(
        "vehicle box: end_probe_distance and free_space_margin must be below 2 m, got " +
        std::to_string(end_probe_distance) + " and " + std::to_string(free_space_margin));
  if (!(heading_min_distance > 0 && heading_min_distance < 1))
    throw std::invalid_argument("vehicle box: heading_min_distance must be in (0, 1), got " +
                                std::to_string(heading_min_distance));
  if (!(heading_band > 0 && heading_band <= 1))
    throw std::invalid_argument("vehicle box: heading_band must be in (0, 1], got " +
                                std::to_string(heading_band));
}

double lShapeYaw(const PointCloud& points, double min_distance) {
  requireFiniteNonEmpty(view(points), "L-shape fit input");
  const std::vector<Eigen::Vector2d> xy = groundProjection(points, 2000);
  // The best heading of `count` steps from `first`; ties keep the earliest, and `start` (scored
  // first) wins ties against all of them.
  auto best = [&](double start, double first, double step, int count, double d0) {
    double best_yaw = start, best_score = closeness(xy, start, d0);
    for (int i = 0; i < count; ++i) {
      const double yaw = first + i * step, score = closeness(xy, yaw, d0);
      if (score > best_score) {
        best_score = score;
        best_yaw = yaw;
      }
    }
    return best_yaw;
  };
  const double coarse = best(0, kDegree, kDegree, 89, min_distance);
  // Refined with the paper's d0: a larger one scores every heading within a degree or two of a
  // dense car's alike (each point within d0 of its edge), so it only picks the neighbourhood.
  constexpr double kRefineMinDistance = 0.01;
  const double fine = best(coarse, coarse - 2 * kDegree, 0.1 * kDegree, 41, kRefineMinDistance);
  return std::fmod(fine + 2 * M_PI, M_PI / 2);
}

OrientedBox fitVehicleBox(const PointCloud& points, const Eigen::Vector2d& sensor,
                          const VehicleBoxConfig& config, const FreeSpace* free_space) {
  config.validate();
  requireFiniteNonEmpty(view(points), "vehicle box input");
  const auto [low, high] = std::minmax_element(
      points.begin(), points.end(),
      [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.z() < b.z(); });
  double yaw = lShapeYaw(lowestBand(points, low->z(), high->z(), config.heading_band),
                         config.heading_min_distance);
  Eigen::Vector2d along(std::cos(yaw), std::sin(yaw)), across(-along.y(), along.x());
  Extent length = extentAlong(points, along, sensor), width = extentAlong(points, across, sensor);
  const Eigen::Vector2d centre =
      along * (length.lo + length.hi) / 2 + across * (width.lo + width.hi) / 2;
  const Eigen::Vector2d sight = centre - sensor;
  const bool end_view = std::max(length.size(), width.size()) <= config.max_end_view_length;
  const bool swap = end_view ? std::fabs(sight.dot(across)) > std::fabs(sight.dot(along))
                             : width.size() > length.size();
  if (swap) {  // the length runs along `across`: turn the axes by +90 degrees
    yaw += M_PI / 2;
    along = Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    across = Eigen::Vector2d(-along.y(), along.x());
    length = extentAlong(points, along, sensor);
    width = extentAlong(points, across, sensor);
  }
  growLength(length, width, along, across, config, free_space);
  width.grow(config.min_seen_width, config.prior_width, config.seen_width_margin, true);
  OrientedBox box;
  const Eigen::Vector2d c =
      along * (length.lo + length.hi) / 2 + across * (width.lo + width.hi) / 2;
  box.center = Eigen::Vector3d(c.x(), c.y(), (low->z() + high->z()) / 2);
  box.yaw = std::remainder(yaw, 2 * M_PI);
  box.length = std::max(length.size(), 1e-3);
  box.width = std::max(width.size(), 1e-3);
  box.height = std::max(high->z() - low->z(), 1e-3);
  return box;
}

FreeSpace::FreeSpace(const PointCloud& sweep, const Eigen::Vector4d& ground_plane,
                     const Eigen::Vector2d& sensor)
    : sensor_(sensor) {
  constexpr double kLowest = 0.3, kHighest = 2.5;  // what stands: a car's body, a pole, a person
  const auto bins = static_cast<std::size_t>(std::lround(360.0 / kBinDeg));
  nearest_standing_.assign(bins, std::numeric_limits<float>::infinity());
  farthest_.assign(bins, 0.0f);
  for (const Eigen::Vector3d& p : sweep) {
    if (!p.allFinite())
      continue;
    const Eigen::Vector2d offset = p.head<2>() - sensor_;
    const auto range = static_cast<float>(offset.norm());
    if (range < 1e-3f)
      continue;
    const std::size_t b = bin(offset);
    farthest_[b] = std::max(farthest_[b], range);
    const double height = ground_plane.head<3>().dot(p) + ground_plane[3];
    if (height >= kLowest && height <= kHighest)
      nearest_standing_[b] = std::min(nearest_standing_[b], range);
  }
}

std::size_t FreeSpace::bin(const Eigen::Vector2d& offset) const {
  const double degrees = std::atan2(offset.y(), offset.x()) / kDegree + 180.0;  // [0, 360]
  return std::min(static_cast<std::size_t>(degrees / kBinDeg), farthest_.size() - 1);
}

bool FreeSpace::seenPast(const Eigen::Vector2d& probe, double margin) const {
  const Eigen::Vector2d offset = probe - sensor_;
  const double range = offset.norm();
  const std::size_t b = bin(offset);
  // Nothing standing before the probe or at it (a car continuing there would return from its own
  // range), and a return beyond: the beam went through where the car would be.
  return farthest_[b] > range + margin && nearest_standing_[b] > range + margin;
}

void BoxRefitConfig::validate() const {
  if (!(std::isfinite(max_heading_change_deg) && max_heading_change_deg > 0 &&
        max_heading_change_deg <= 90))
    throw std::invalid_argument("max_heading_change_deg must be in (0, 90] degrees, got " +
                                std::to_string(max_heading_change_deg));
  if (!(std::isfinite(max_center_shift_m) && max_center_shift_m > 0))
    throw std::invalid_argument("max_center_shift_m must be finite and > 0, got " +
                                std::to_string(max_center_shift_m));
}

std::optional<OrientedBox> refitVehicleBox(const PointCloud& seen, const OrientedBox& given,
                                           const BoxRefitConfig& refit,
                                           const VehicleBoxConfig& config) {
  refit.validate();
  OrientedBox box = fitVehicleBox(seen, Eigen::Vector2d::Zero(), config);
  double turn = std::remainder(box.yaw - given.yaw, 2 * M_PI);
  if (std::fabs(turn) > M_PI / 2) {  // the given box's sense: the track's front stays its front
    box.yaw = std::remainder(box.yaw + M_PI, 2 * M_PI);
    turn = std::remainder(box.yaw - given.yaw, 2 * M_PI);
  }
  const double shift = (box.center - given.center).head<2>().norm();
  if (std::fabs(turn) > refit.max_heading_change_deg * kDegree || shift > refit.max_center_shift_m)
    return std::nullopt;
  box.center.z() = given.center.z();
  box.height = given.height;
  return box;
}

}  // namespace lidar_completion

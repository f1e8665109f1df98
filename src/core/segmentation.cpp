#include "lidar_completion/core/segmentation.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

#include "lidar_completion/core/nearest_neighbor.h"

namespace lidar_completion {

PointCloud segmentPoints(const PointCloud& sweep, const Segment& segment) {
  PointCloud points;
  points.reserve(segment.indices.size());
  for (auto i : segment.indices)
    points.push_back(sweep[static_cast<std::size_t>(i)]);
  return points;
}

std::vector<Segment> segmentByBoxes(const PointCloud& sweep, const std::vector<OrientedBox>& boxes,
                                    const BoxCrop& crop) {
  crop.validate();
  std::vector<Segment> segments(boxes.size());
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    segments[b].box = boxes[b];
    // A box far from every point is rejected cheaply by its bounding radius.
    const double radius =
        0.5 * std::sqrt(boxes[b].length * boxes[b].length + boxes[b].width * boxes[b].width +
                        boxes[b].height * boxes[b].height) +
        crop.margin * std::sqrt(3.0);
    for (std::size_t i = 0; i < sweep.size(); ++i) {
      if ((sweep[i] - boxes[b].center).squaredNorm() > radius * radius)
        continue;
      if (crop.keeps(boxes[b], sweep[i]))
        segments[b].indices.push_back(static_cast<std::int64_t>(i));
    }
  }
  return segments;
}

namespace {

/// 0 at `zero_at`, 1 at `one_at`, linear between (either order).
double ramp(double x, double zero_at, double one_at) {
  const double t = (x - zero_at) / (one_at - zero_at);
  return std::clamp(t, 0.0, 1.0);
}

/// 1 inside [lo, hi], falling to 0 at lo * (1 - soft) and hi * (1 + soft).
double within(double x, double lo, double hi, double soft = 0.15) {
  return ramp(x, lo * (1 - soft), lo) * ramp(x, hi * (1 + soft), hi);
}

}  // namespace

void VehicleScoreConfig::validate() const {
  auto range = [](double lo, double hi, const char* what) {
    if (!(lo > 0 && hi > lo))
      throw std::invalid_argument(std::string("vehicle score: need 0 < ") + what);
  };
  range(min_height, max_height, "min_height < max_height");
  range(min_length, max_length, "min_length < max_length");
  range(min_face_length, max_face_length, "min_face_length < max_face_length");
  range(min_van_length, max_length, "min_van_length < max_length");
  range(min_van_height, max_height, "min_van_height < max_height");
  if (!(min_point_ratio > 0))
    throw std::invalid_argument("vehicle score: min_point_ratio must be > 0");
  if (!(min_top_drop > 0 && min_top_drop < 1))
    throw std::invalid_argument("vehicle score: min_top_drop must be in (0, 1)");
  if (!(min_facing > 0 && min_facing < 1))
    throw std::invalid_argument("vehicle score: min_facing must be in (0, 1)");
}

double vehicleScore(const ClusterEvidence& e, const VehicleScoreConfig& c) {
  const double profile = within(e.length, c.min_length, c.max_length) *
                         ramp(e.top_drop, 0.5 * c.min_top_drop, c.min_top_drop);
  const double face = within(e.length, c.min_face_length, c.max_face_length) *
                      ramp(e.facing, c.min_facing - 0.1, c.min_facing);
  const double van = within(e.length, c.min_van_length, c.max_length) *
                     ramp(e.height, 0.9 * c.min_van_height, c.min_van_height);
  return within(e.height, c.min_height, c.max_height) *
         ramp(e.point_ratio, 0.5 * c.min_point_ratio, c.min_point_ratio) *
         std::max({profile, face, van});
}

double expectedCarPoints(double distance) {
  // Band centres (m) and median points per car of docs/DATA.md's table.
  static const double kDistance[] = {7, 12.5, 17.5, 22.5, 27.5, 32.5, 37.5};
  static const double kPoints[] = {5817, 916, 356, 195, 112, 82, 49};
  const double d = std::clamp(distance, kDistance[0], kDistance[6]);
  int k = 0;
  while (k < 5 && d > kDistance[k + 1])
    ++k;
  const double t = (d - kDistance[k]) / (kDistance[k + 1] - kDistance[k]);
  return std::exp((1 - t) * std::log(kPoints[k]) + t * std::log(kPoints[k + 1]));
}

ClusterEvidence describeCluster(const PointCloud& points, const OrientedBox& box,
                                const Eigen::Vector4d& ground_plane) {
  const Eigen::Vector3d n = ground_plane.head<3>();
  const double d = ground_plane[3];
  ClusterEvidence e;
  e.length = box.length;
  e.width = box.width;
  e.points = points.size();
  e.distance = std::hypot(box.center.x(), box.center.y());
  e.point_ratio = static_cast<double>(points.size()) / expectedCarPoints(e.distance);
  double top[5] = {0, 0, 0, 0, 0};
  for (const auto& p : points) {
    const double h = n.dot(p) + d;
    e.height = std::max(e.height, h);
    const double u = box.toBox(p).x() / std::max(box.length, 1e-6) + 0.5;  // 0..1 along it
    const int bin = std::clamp(static_cast<int>(u * 5), 0, 4);
    top[bin] = std::max(top[bin], h);
  }
  const double roof = std::max({top[1], top[2], top[3]});
  e.top_drop = roof > 0 ? 1 - std::min(top[0], top[4]) / roof : 0;
  const Eigen::Vector2d axis(std::cos(box.yaw), std::sin(box.yaw));
  const Eigen::Vector2d sight = box.center.head<2>().normalized();
  e.facing = std::abs(axis.x() * sight.y() - axis.y() * sight.x());
  return e;
}

void ClusterSegmenterConfig::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0))
      throw std::invalid_argument(std::string("cluster segmenter: ") + name + " must be > 0");
  };
  positive(ground_distance, "ground_distance");
  positive(max_range, "max_range");
  positive(max_height, "max_height");
  positive(cluster_tolerance, "cluster_tolerance");
  if (split_levels < 0 || split_levels > 5)
    throw std::invalid_argument("cluster segmenter: split_levels must be in [0, 5]");
  if (ground_iterations < 1)
    throw std::invalid_argument("cluster segmenter: ground_iterations must be >= 1");
  if (!(max_ground_slope_deg > 0 && max_ground_slope_deg < 90)) {
    throw std::invalid_argument("cluster segmenter: max_ground_slope_deg must be in (0, 90)");
  }
  if (min_cluster_points < 1 || max_cluster_points < min_cluster_points) {
    throw std::invalid_argument(
        "cluster segmenter: need 1 <= min_cluster_points <= max_cluster_points");
  }
  if (min_length > max_length || min_width > max_width || min_height > max_height_box) {
    throw std::invalid_argument("cluster segmenter: a min box size exceeds its max");
  }
  if (!(min_vehicle_score >= 0 && min_vehicle_score <= 1))
    throw std::invalid_argument("cluster segmenter: min_vehicle_score must be in [0, 1]");
  score.validate();
  vehicle_box.validate();
}

void fitGround(const PointCloud& sweep, const ClusterSegmenterConfig& config,
               ClusterSegmentation& result) {
  // The candidates as three contiguous coordinate arrays: the inlier count, the whole cost,
  // then vectorises (1.9x faster than counting through an index list; docs/BENCHMARKS.md).
  std::vector<double> xs, ys, zs;
  for (const auto& p : sweep) {
    if (p.allFinite() && p.z() < config.ground_search_height) {
      xs.push_back(p.x());
      ys.push_back(p.y());
      zs.push_back(p.z());
    }
  }
  const std::size_t m = xs.size();
  if (m < 3)
    return;
  std::mt19937_64 rng(config.seed);
  const double cos_slope = std::cos(config.max_ground_slope_deg * M_PI / 180);
  std::size_t best_inliers = 0;
  std::uniform_int_distribution<std::size_t> pick(0, m - 1);
  auto at = [&](std::size_t k) { return Eigen::Vector3d(xs[k], ys[k], zs[k]); };
  for (int it = 0; it < config.ground_iterations; ++it) {
    const Eigen::Vector3d a = at(pick(rng)), b = at(pick(rng)), c = at(pick(rng));
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9)
      continue;
    n.normalize();
    if (n.z() < 0)
      n = -n;
    if (n.z() < cos_slope)
      continue;
    const double d = -n.dot(a), nx = n.x(), ny = n.y(), nz = n.z(), t = config.ground_distance;
    std::size_t inliers = 0;
    for (std::size_t k = 0; k < m; ++k)
      inliers += std::abs(nx * xs[k] + ny * ys[k] + nz * zs[k] + d) < t;
    if (inliers > best_inliers) {
      best_inliers = inliers;
      result.ground_plane << n, d;
      result.ground_found = true;
    }
  }
}

namespace {

/// The plane heights are measured from: the fitted one, or z = ground_search_height.
Eigen::Vector4d heightPlane(const ClusterSegmentation& result,
                            const ClusterSegmenterConfig& config) {
  return result.ground_found ? result.ground_plane
                             : Eigen::Vector4d(0, 0, 1, -config.ground_search_height);
}

/// The box of a cluster, stood on the ground: vehicles touch it, their lowest returns may not.
OrientedBox groundedBox(const PointCloud& points, const ClusterSegmentation& result) {
  OrientedBox box = fitOrientedBox(points);
  if (!result.ground_found)
    return box;
  const Eigen::Vector3d n = result.ground_plane.head<3>();
  const double d = result.ground_plane[3];
  const double bottom = box.center.z() - box.height / 2;
  const double ground_z = -(d + n.x() * box.center.x() + n.y() * box.center.y()) / n.z();
  if (bottom > ground_z) {
    box.height += bottom - ground_z;
    box.center.z() -= (bottom - ground_z) / 2;
  }
  return box;
}

/// fitVehicleBox from the sensor at the origin, with the grounded box's height and bottom.
OrientedBox wholeVehicleBox(const PointCloud& points, const OrientedBox& grounded,
                            const VehicleBoxConfig& config, const FreeSpace* free_space) {
  OrientedBox box = fitVehicleBox(points, Eigen::Vector2d::Zero(), config, free_space);
  box.center.z() = grounded.center.z();
  box.height = grounded.height;
  return box;
}

bool tooLarge(const OrientedBox& box, const ClusterSegmenterConfig& c) {
  return box.length > c.max_length || box.width > c.max_width || box.height > c.max_height_box;
}

bool withinLimits(const OrientedBox& box, const ClusterSegmenterConfig& c) {
  return !tooLarge(box, c) && box.length >= c.min_length && box.width >= c.min_width &&
         box.height >= c.min_height;
}

/// Cuts a cluster longer than a vehicle where its top, along the box length, is lowest: cars
/// parked nose to tail touch in the ground projection, but their roofs are separated by a dip
/// to bonnet or boot height. Returns the two halves (members' ids), or nothing when no cut
/// leaves min_length on both sides or the dip is shallower than a tenth of the lower roof.
std::vector<std::vector<std::int64_t>> cutAtLowestTop(const PointCloud& kept,
                                                      const std::vector<std::int64_t>& ids,
                                                      const OrientedBox& box,
                                                      const Eigen::Vector4d& plane,
                                                      const ClusterSegmenterConfig& config) {
  constexpr double kBin = 0.2;
  const int bins = std::max(1, static_cast<int>(std::ceil(box.length / kBin)));
  std::vector<double> top(static_cast<std::size_t>(bins), 0);
  std::vector<int> bin_of(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const Eigen::Vector3d& p = kept[static_cast<std::size_t>(ids[k])];
    const double u = box.toBox(p).x() + box.length / 2;
    bin_of[k] = std::clamp(static_cast<int>(u / kBin), 0, bins - 1);
    auto& t = top[static_cast<std::size_t>(bin_of[k])];
    t = std::max(t, plane.head<3>().dot(p) + plane[3]);
  }
  const int margin = static_cast<int>(std::ceil(config.min_length / kBin));
  int cut = -1;
  for (int b = margin; b < bins - margin; ++b) {
    if (cut < 0 || top[static_cast<std::size_t>(b)] < top[static_cast<std::size_t>(cut)])
      cut = b;
  }
  if (cut < 0)
    return {};
  const double left = *std::max_element(top.begin(), top.begin() + cut);
  const double right = *std::max_element(top.begin() + cut + 1, top.end());
  if (top[static_cast<std::size_t>(cut)] > 0.9 * std::min(left, right))
    return {};
  std::vector<std::vector<std::int64_t>> halves(2);
  for (std::size_t k = 0; k < ids.size(); ++k)
    halves[bin_of[k] <= cut ? 0 : 1].push_back(ids[k]);
  return halves;
}

/// Clusters `kept[members]` at `tolerance` into result.segments. A cluster too large for a
/// vehicle is clustered again, in its ground projection (xy) at 0.6x the tolerance, up to
/// `splits_left` times: cars parked nose to tail or beside a pole are often closer than the
/// tolerance, and in xy a car's rings fall on one outline, so it splits at a gap without falling
/// apart into rings as a 3D clustering at that tolerance would far away. One still too long is
/// cut at the lowest point of its top (cutAtLowestTop), each half clustered again.
/// What clusterInto needs besides the members: the clustering input and the sweep's free space.
struct ClusterInput {
  const PointCloud& kept;
  const std::vector<std::int64_t>& kept_index;
  const FreeSpace* free_space;  ///< nullptr: boxes grown without it
};

void clusterInto(const ClusterInput& input, const std::vector<std::int64_t>& members,
                 double tolerance, int splits_left, bool flat, const ClusterSegmenterConfig& config,
                 ClusterSegmentation& result) {
  const PointCloud& kept = input.kept;
  PointCloud cloud;
  for (auto m : members) {
    cloud.push_back(kept[static_cast<std::size_t>(m)]);
    if (flat)
      cloud.back().z() = 0;
  }
  for (const auto& cluster :
       euclideanClusters(cloud, tolerance, config.min_cluster_points, config.max_cluster_points)) {
    PointCloud points;
    std::vector<std::int64_t> ids;
    for (auto k : cluster) {
      ids.push_back(members[static_cast<std::size_t>(k)]);
      points.push_back(kept[static_cast<std::size_t>(ids.back())]);
    }
    const OrientedBox box = groundedBox(points, result);
    if (tooLarge(box, config) && splits_left > 0) {
      clusterInto(input, ids, 0.6 * tolerance, splits_left - 1, true, config, result);
      continue;
    }
    if (box.length > config.max_length && config.split_levels > 0) {
      const auto halves = cutAtLowestTop(kept, ids, box, heightPlane(result, config), config);
      for (const auto& half : halves)
        clusterInto(input, half, tolerance, 0, true, config, result);
      if (!halves.empty())
        continue;
    }
    if (!withinLimits(box, config))
      continue;
    Segment s;
    s.box = box;
    s.evidence = describeCluster(points, box, heightPlane(result, config));
    s.vehicle_score = vehicleScore(s.evidence, config.score);
    s.vehicle = s.vehicle_score >= config.min_vehicle_score;
    if (s.vehicle && config.vehicle_boxes)
      s.box = wholeVehicleBox(points, box, config.vehicle_box, input.free_space);
    for (auto id : ids)
      s.indices.push_back(input.kept_index[static_cast<std::size_t>(id)]);
    std::sort(s.indices.begin(), s.indices.end());
    result.segments.push_back(std::move(s));
  }
}

}  // namespace

PointCloud clusteringInput(const PointCloud& sweep, const Eigen::Vector4d& plane,
                           const ClusterSegmenterConfig& config, std::vector<std::int64_t>* index,
                           std::size_t* ground_points) {
  PointCloud kept;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const Eigen::Vector3d& p = sweep[i];
    if (!p.allFinite() || std::hypot(p.x(), p.y()) > config.max_range)
      continue;
    const double height = plane.head<3>().dot(p) + plane[3];
    if (height < config.ground_distance) {
      if (ground_points)
        ++*ground_points;
      continue;
    }
    if (height > config.max_height + config.max_height_box)
      continue;
    kept.push_back(p);
    if (index)
      index->push_back(static_cast<std::int64_t>(i));
  }
  return kept;
}

ClusterSegmentation segmentByClusters(const PointCloud& sweep,
                                      const ClusterSegmenterConfig& config) {
  config.validate();
  ClusterSegmentation result;
  fitGround(sweep, config, result);
  std::vector<std::int64_t> kept_index;
  const PointCloud kept = clusteringInput(sweep, heightPlane(result, config), config, &kept_index,
                                          &result.ground_points);
  std::vector<std::int64_t> all(kept.size());
  for (std::size_t k = 0; k < all.size(); ++k)
    all[k] = static_cast<std::int64_t>(k);
  std::optional<FreeSpace> free_space;
  if (config.vehicle_boxes && config.vehicle_box.occlusion_aware_length)
    free_space.emplace(sweep, heightPlane(result, config));
  clusterInto({kept, kept_index, free_space ? &*free_space : nullptr}, all,
              config.cluster_tolerance, config.split_levels, false, config, result);
  return result;
}

}  // namespace lidar_completion

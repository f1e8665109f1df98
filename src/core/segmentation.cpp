#include "lidar_completion/core/segmentation.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

#include "lidar_completion/core/nearest_neighbor.h"

namespace lidar_completion {

std::vector<Segment> segmentByBoxes(const PointCloud& sweep, const std::vector<OrientedBox>& boxes,
                                    double margin) {
  std::vector<Segment> segments(boxes.size());
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    segments[b].box = boxes[b];
    // A box far from every point is rejected cheaply by its bounding radius.
    const double radius =
        0.5 * std::sqrt(boxes[b].length * boxes[b].length + boxes[b].width * boxes[b].width +
                        boxes[b].height * boxes[b].height) +
        margin;
    for (std::size_t i = 0; i < sweep.size(); ++i) {
      if ((sweep[i] - boxes[b].center).squaredNorm() > radius * radius)
        continue;
      if (boxes[b].contains(sweep[i], margin))
        segments[b].indices.push_back(static_cast<std::int64_t>(i));
    }
  }
  return segments;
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
}

ClusterSegmentation segmentByClusters(const PointCloud& sweep,
                                      const ClusterSegmenterConfig& config) {
  config.validate();
  ClusterSegmentation result;
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    if (sweep[i].allFinite() && sweep[i].z() < config.ground_search_height)
      candidates.push_back(i);
  }
  // RANSAC for the ground plane.
  std::mt19937_64 rng(config.seed);
  const double cos_slope = std::cos(config.max_ground_slope_deg * M_PI / 180);
  std::size_t best_inliers = 0;
  if (candidates.size() >= 3) {
    std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
    for (int it = 0; it < config.ground_iterations; ++it) {
      const Eigen::Vector3d a = sweep[candidates[pick(rng)]], b = sweep[candidates[pick(rng)]],
                            c = sweep[candidates[pick(rng)]];
      Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() < 1e-9)
        continue;
      n.normalize();
      if (n.z() < 0)
        n = -n;
      if (n.z() < cos_slope)
        continue;
      const double d = -n.dot(a);
      std::size_t inliers = 0;
      for (std::size_t i : candidates)
        inliers += std::abs(n.dot(sweep[i]) + d) < config.ground_distance;
      if (inliers > best_inliers) {
        best_inliers = inliers;
        result.ground_plane << n, d;
        result.ground_found = true;
      }
    }
  }
  const Eigen::Vector3d n = result.ground_plane.head<3>();
  const double d = result.ground_plane[3];
  // Without a plane, fall back to the lowest candidate height.
  PointCloud kept;
  std::vector<std::int64_t> kept_index;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const Eigen::Vector3d& p = sweep[i];
    if (!p.allFinite())
      continue;
    if (std::hypot(p.x(), p.y()) > config.max_range)
      continue;
    const double height = result.ground_found ? n.dot(p) + d : p.z() - config.ground_search_height;
    if (height < config.ground_distance) {
      ++result.ground_points;
      continue;
    }
    if (height > config.max_height + config.max_height_box)
      continue;
    kept.push_back(p);
    kept_index.push_back(static_cast<std::int64_t>(i));
  }
  for (const auto& cluster : euclideanClusters(
           kept, config.cluster_tolerance, config.min_cluster_points, config.max_cluster_points)) {
    PointCloud points;
    for (auto k : cluster)
      points.push_back(kept[static_cast<std::size_t>(k)]);
    OrientedBox box = fitOrientedBox(points);
    if (result.ground_found) {
      // Stand the box on the ground: vehicles touch it, their lowest returns may not.
      const double bottom = box.center.z() - box.height / 2;
      const double ground_z = -(d + n.x() * box.center.x() + n.y() * box.center.y()) / n.z();
      if (bottom > ground_z) {
        box.height += bottom - ground_z;
        box.center.z() -= (bottom - ground_z) / 2;
      }
    }
    if (box.length < config.min_length || box.length > config.max_length ||
        box.width < config.min_width || box.width > config.max_width ||
        box.height < config.min_height || box.height > config.max_height_box) {
      continue;
    }
    Segment s;
    s.box = box;
    for (auto k : cluster)
      s.indices.push_back(kept_index[static_cast<std::size_t>(k)]);
    result.segments.push_back(std::move(s));
  }
  return result;
}

}  // namespace lidar_completion

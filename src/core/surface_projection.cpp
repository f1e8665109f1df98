#include "lidar_completion/core/surface_projection.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_completion/core/nearest_neighbor.h"
#include "lidar_completion/core/sampling.h"

namespace lidar_completion {
namespace {

/// The neighbourhood's weighted variance across its main direction (second eigenvalue), relative
/// to the variance along it (largest), below which the neighbours are a line (set on the
/// validation split with the radius).
constexpr double kMinPlaneSpread = 0.05;

/// p projected onto the weighted plane of `neighbors` (indices into surface); p itself when they
/// lie along a line. weights: scratch space, reused across calls.
Eigen::Vector3d projectOntoLocalPlane(const Eigen::Vector3d& p, const PointCloud& surface,
                                      const std::vector<std::int64_t>& neighbors,
                                      const std::vector<double>& squared_distances,
                                      double inverse_scale, std::vector<double>& weights) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double weight_sum = 0;
  weights.resize(neighbors.size());
  for (std::size_t j = 0; j < neighbors.size(); ++j) {
    weights[j] = std::exp(-squared_distances[j] * inverse_scale);
    mean += weights[j] * surface[static_cast<std::size_t>(neighbors[j])];
    weight_sum += weights[j];
  }
  mean /= weight_sum;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < neighbors.size(); ++j) {
    const Eigen::Vector3d d = surface[static_cast<std::size_t>(neighbors[j])] - mean;
    covariance += weights[j] * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);  // closed form for 3 x 3: a fifth of the iterative cost
  // Neighbours along one scan line fix no plane (any normal across the line fits): left alone.
  if (solver.eigenvalues()(1) < kMinPlaneSpread * solver.eigenvalues()(2))
    return p;
  const Eigen::Vector3d normal = solver.eigenvectors().col(0);  // least variance
  return p - (p - mean).dot(normal) * normal;
}

}  // namespace

void SurfaceProjectionConfig::validate() const {
  if (!std::isfinite(radius) || radius < 0 || radius > 1)
    throw std::invalid_argument("surface_projection radius must be in [0, 1] (0 = off), got " +
                                std::to_string(radius));
  if (min_neighbors < 3)
    throw std::invalid_argument("surface_projection min_neighbors must be >= 3, got " +
                                std::to_string(min_neighbors));
  if (max_measured_points != 0 && max_measured_points < min_neighbors)
    throw std::invalid_argument(
        "surface_projection max_measured_points (" + std::to_string(max_measured_points) +
        ") must be 0 (all) or >= min_neighbors (" + std::to_string(min_neighbors) + ")");
  if (max_neighbors < min_neighbors)
    throw std::invalid_argument("surface_projection max_neighbors (" +
                                std::to_string(max_neighbors) + ") must be >= min_neighbors (" +
                                std::to_string(min_neighbors) + ")");
}

PointCloud projectOntoMeasuredSurface(const PointCloud& completion, const PointCloud& measured,
                                      const SurfaceProjectionConfig& config) {
  config.validate();
  requireFiniteNonEmpty(view(completion), "surface projection: completion");
  requireFiniteNonEmpty(view(measured), "surface projection: measured points");
  PointCloud out = completion;
  if (!config.enabled() || measured.size() < config.min_neighbors)
    return out;
  PointCloud thinned;  // the measured points thinned and/or with their mirror images
  const bool thin = config.max_measured_points > 0 && measured.size() > config.max_measured_points;
  if (thin) {
    thinned = fixedSubset(measured, config.max_measured_points);
  } else if (config.mirror) {
    thinned = measured;
  }
  if (config.mirror) {
    const std::size_t seen = thinned.size();
    thinned.reserve(2 * seen);
    for (std::size_t i = 0; i < seen; ++i) {
      const Eigen::Vector3d q = thinned[i];
      thinned.emplace_back(q.x(), q.y(), -q.z());
    }
  }
  const PointCloud& surface = thin || config.mirror ? thinned : measured;
  const KdTree<double> tree(view(surface));
  const double squared_radius = config.radius * config.radius;
  const double inverse_scale = 4.0 / squared_radius;
  std::vector<std::int64_t> neighbors;
  std::vector<double> squared_distances, weights;
  for (Eigen::Vector3d& p : out) {
    // Bounded by the radius, the search ends early for points out of reach and prunes the
    // rest by it (2.5x cheaper than a nearest-point test and an unbounded search).
    tree.nearestK(p.data(), config.max_neighbors, neighbors, squared_distances, squared_radius);
    if (neighbors.size() < config.min_neighbors)
      continue;
    p = projectOntoLocalPlane(p, surface, neighbors, squared_distances, inverse_scale, weights);
  }
  return out;
}

}  // namespace lidar_completion

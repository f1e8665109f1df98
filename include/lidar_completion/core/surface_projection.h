#pragma once
/// Test-time refinement of a completion with the measured points it was made from: where the
/// sensor saw the surface (or its mirror image, below), the network's points are moved onto it;
/// elsewhere they stay where the network put them. The point count and the points' order are kept.
///
/// Each completion point p with at least min_neighbors measured points among its max_neighbors
/// nearest within `radius` is projected onto the plane fitted to those points with Gaussian
/// weights w = exp(-4 |q - p|^2 / radius^2): p' = p - ((p - m) . n) n, with m the weighted mean
/// and n the direction of least weighted variance (a first-order moving-least-squares
/// projection). Neighbours that lie along a line (one scan line: the variance across it under
/// 5% of the variance along it) fix no plane, and the point is left alone. It moves p along the
/// surface normal only, so the network's spacing along the surface (its coverage) is kept while its
/// offset from the seen surface is removed. With `mirror`, the measured points reflected in z = 0
/// count as measured too: in the canonical car frame that is the car's plane of left-right
/// symmetry, so the seen side stands in for the unseen one (it needs a box centred on the car, as
/// the network's mirrored seeds do). docs/RESULTS.md ("Projecting onto the measured surface") chose
/// the defaults on the validation split.
#include <cstddef>

#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

struct SurfaceProjectionConfig {
  /// Neighbourhood radius in the cloud's units: the canonical car frame, length 1, so 0.05 is 5%
  /// of the car's length (22 cm on a 4.5 m car). 0 turns the projection off.
  double radius = 0.05;
  std::size_t min_neighbors = 5;  ///< fewer measured points in reach: the point is left alone
  /// nearest measured points used per point (bounds the cost; 16 and 32 are level on validation)
  std::size_t max_neighbors = 16;
  /// A scan with more measured points is thinned to this many (drawn uniformly, fixed seed, so
  /// the same input gives the same output) before the search tree is built: a close car has
  /// 5,000-30,000 points and the tree over them (and their mirror image) costs more than the
  /// queries. 0: all of them.
  std::size_t max_measured_points = 4096;
  /// Also project onto the measured points mirrored in z = 0 (canonical frame: the car's plane of
  /// symmetry).
  bool mirror = true;

  bool enabled() const { return radius > 0; }
  /// Throws std::invalid_argument naming the field: radius finite in [0, 1], min_neighbors >= 3
  /// (a plane needs three points), max_neighbors >= min_neighbors, max_measured_points 0 or
  /// >= min_neighbors.
  void validate() const;
};

/// completion: the network's points; measured: the points it was completed from, in the same
/// frame. Returns the completion with its points near the measured surface projected onto it
/// (the completion unchanged when the projection is off). Throws InvalidInput on an empty or
/// non-finite cloud and std::invalid_argument on a bad config.
PointCloud projectOntoMeasuredSurface(const PointCloud& completion, const PointCloud& measured,
                                      const SurfaceProjectionConfig& config);

}  // namespace lidar_completion

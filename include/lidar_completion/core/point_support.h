#pragma once
/// How far each point of a completion is from what the sensor measured: a planner that grasps or
/// plans only on observed surface thresholds these instead of trusting every point alike. The
/// completion is a guess wherever the scan did not look (docs/RESULTS.md, "Measuring the
/// wheels"); the mirror distance adds the car's left-right symmetry as evidence, which holds
/// only as far as the box is centred on the car.
#include <vector>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

/// Per point of the completion, in its order; metres when the clouds are in metres (any rigid
/// frame: distances do not depend on it).
struct PointSupport {
  std::vector<float> seen_m;    ///< to the nearest measured point
  std::vector<float> mirror_m;  ///< to the nearest measured point mirrored in the box's plane of
                                ///< symmetry (its vertical plane through the centre and length)
};

/// `points` and `measured` in the frame of `box` (the box the object was completed in). Throws
/// InvalidInput when `measured` is empty or either cloud holds a non-finite point.
PointSupport pointSupport(const PointCloud& points, const PointCloud& measured,
                          const OrientedBox& box);

/// p mirrored in the box's plane of symmetry (the plane through its centre spanned by its length
/// axis and the vertical).
Eigen::Vector3d mirrorInBox(const Eigen::Vector3d& p, const OrientedBox& box);

}  // namespace lidar_completion

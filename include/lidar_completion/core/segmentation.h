#pragma once
/// Segmenting objects out of a LiDAR sweep without ROS: by known boxes (PCN's KITTI protocol:
/// the points inside each box), or, for stacks without tracks, by ground removal, Euclidean
/// clustering and an oriented box fit.

#include <cstdint>
#include <vector>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

struct Segment {
  std::vector<std::int64_t> indices;  ///< into the sweep, increasing
  OrientedBox box;
};

/// For each box, the sweep points inside it grown by `margin`.
std::vector<Segment> segmentByBoxes(const PointCloud& sweep, const std::vector<OrientedBox>& boxes,
                                    double margin = 0.0);

struct ClusterSegmenterConfig {
  // Ground: a RANSAC plane among the points below `ground_search_height` (sensor frame, metres).
  double ground_search_height = -1.0;  ///< only points lower than this can be ground
  double ground_distance = 0.15;       ///< metres from the plane counted as ground
  double max_ground_slope_deg = 10.0;  ///< the plane's normal within this of +z
  int ground_iterations = 100;
  // Region of interest and clustering.
  double max_range = 50.0;  ///< metres in xy
  double max_height = 1.5;  ///< metres above the ground plane
  double cluster_tolerance = 0.5;
  std::size_t min_cluster_points = 20;
  std::size_t max_cluster_points = 30000;
  // Keep clusters whose box looks like a vehicle.
  double min_length = 1.5, max_length = 8.0, min_width = 0.5, max_width = 3.5, min_height = 0.4,
         max_height_box = 3.5;
  std::uint64_t seed = 1;
  void validate() const;
};

struct ClusterSegmentation {
  std::vector<Segment> segments;
  std::size_t ground_points = 0;
  Eigen::Vector4d ground_plane{0, 0, 1, 0};  ///< n.p + d = 0, n up
  bool ground_found = false;
};

ClusterSegmentation segmentByClusters(const PointCloud& sweep,
                                      const ClusterSegmenterConfig& config = {});

}  // namespace lidar_completion

#pragma once
/// Segmenting objects out of a LiDAR sweep without ROS: by known boxes (PCN's KITTI protocol:
/// the points inside each box), or, for stacks without tracks, by ground removal, Euclidean
/// clustering and an oriented box fit.

#include <cstdint>
#include <vector>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/point_cloud.h"
#include "lidar_completion/core/vehicle_box.h"

namespace lidar_completion {

/// What a cluster shows of its shape, the evidence of its vehicle score. Heights are metres
/// above the ground plane.
struct ClusterEvidence {
  double length = 0, width = 0, height = 0;  ///< the fitted box, standing on the ground (m)
  double distance = 0;                       ///< box centre from the sensor in xy (m)
  std::size_t points = 0;
  /// points / the points a car shows at this distance (the simulator's median at that distance,
  /// docs/DATA.md): a fragment cut off a larger object shows far fewer.
  double point_ratio = 0;
  /// 1 - (lower of the two end fifths' top heights) / (highest top of the middle three fifths),
  /// along the box length: a car's bonnet or boot is lower than its roof (0.3-0.5), a hedge's
  /// or a wall's top is flat (< 0.15).
  double top_drop = 0;
  /// |sin| of the angle between the box length and the line of sight: 1 when the long side faces
  /// the sensor, as the rear or front of a car ahead does (its length is then the car's width).
  double facing = 0;
};

/// Vehicle score in [0, 1] of one cluster: its height and point count, times the best of three
/// ways a vehicle shows itself: a car's profile (car length, a roof above bonnet or boot), a
/// car's rear or front facing the sensor (car width, flat top), or a van's tall box.
struct VehicleScoreConfig {
  double min_height = 1.0, max_height = 2.8;  ///< box top above the ground (m)
  double min_point_ratio = 0.1;               ///< fewer points than this share: a fragment
  // A car's profile.
  double min_length = 1.6, max_length = 8.0;  ///< cars, vans, pickups, limousines, or a part (m)
  double min_top_drop = 0.16;                 ///< below this the top is flat
  // A rear or front facing the sensor.
  double min_face_length = 1.3, max_face_length = 2.2;  ///< a car's width (m)
  double min_facing = 0.85;
  // A van's tall box.
  double min_van_height = 1.8, min_van_length = 3.5;
  void validate() const;
};
double vehicleScore(const ClusterEvidence& evidence, const VehicleScoreConfig& config = {});
/// The evidence of one cluster (sensor frame) with its fitted box, above the ground plane
/// n.p + d = 0 given as (n, d), n up.
ClusterEvidence describeCluster(const PointCloud& points, const OrientedBox& box,
                                const Eigen::Vector4d& ground_plane);

struct Segment {
  std::vector<std::int64_t> indices;  ///< into the sweep, increasing
  /// By boxes: the given box. By clusters: the smallest box around the points, stood on the
  /// ground; for a vehicle with ClusterSegmenterConfig::vehicle_boxes, its whole box
  /// (fitVehicleBox, stood on the ground).
  OrientedBox box;
  /// Cluster segmentation only: the evidence, its vehicle score and whether it passed
  /// min_vehicle_score (segments by boxes: -1 and true).
  ClusterEvidence evidence;
  double vehicle_score = -1;
  bool vehicle = true;
};

/// The sweep points of `segment` (its indices into `sweep`), in order.
PointCloud segmentPoints(const PointCloud& sweep, const Segment& segment);

/// For each box, the sweep points it keeps under `crop` (canonical_frame.h).
std::vector<Segment> segmentByBoxes(const PointCloud& sweep, const std::vector<OrientedBox>& boxes,
                                    const BoxCrop& crop = {});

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
  /// A cluster too large for a vehicle is clustered again at 0.6x the tolerance, up to this many
  /// times (0 = never): cars parked nose to tail or beside a pole are often closer than it.
  int split_levels = 2;
  // Keep clusters whose box looks like a vehicle.
  double min_length = 1.5, max_length = 8.0, min_width = 0.5, max_width = 3.5, min_height = 0.4,
         max_height_box = 3.5;
  std::uint64_t seed = 1;
  // Clusters inside the box limits above are segments; those scoring at least
  // min_vehicle_score are vehicles, the others are kept with vehicle = false.
  VehicleScoreConfig score;
  double min_vehicle_score = 0.5;
  /// Vehicles get the box of the whole vehicle, grown away from the sensor at the sweep frame's
  /// origin (core/vehicle_box.h), instead of the smallest box around what is seen: the box the
  /// completion canonicalises by. The evidence and score use the smallest box either way.
  bool vehicle_boxes = true;
  VehicleBoxConfig vehicle_box;
  void validate() const;
};

/// Median points a car shows at `distance` metres (HDL-64E, the simulator's table in
/// docs/DATA.md, interpolated in log space; clamped outside 7-37.5 m).
double expectedCarPoints(double distance);

struct ClusterSegmentation {
  std::vector<Segment> segments;
  std::size_t ground_points = 0;
  Eigen::Vector4d ground_plane{0, 0, 1, 0};  ///< n.p + d = 0, n up
  bool ground_found = false;
};

/// The first stage of segmentByClusters: RANSAC for the ground plane among the finite points
/// lower than ground_search_height; sets ground_plane and ground_found of `result`.
void fitGround(const PointCloud& sweep, const ClusterSegmenterConfig& config,
               ClusterSegmentation& result);

/// The second stage: the points segmentByClusters clusters, in sweep order: finite, within
/// max_range of the sensor (xy), and between ground_distance and max_height + max_height_box
/// above `plane` (n.p + d = height). Their sweep indices go to `index` and the count of points
/// below ground_distance to `ground_points` when given. PCL's clustering is compared on the same
/// points (test_segmentation, bench_segmentation).
PointCloud clusteringInput(const PointCloud& sweep, const Eigen::Vector4d& plane,
                           const ClusterSegmenterConfig& config,
                           std::vector<std::int64_t>* index = nullptr,
                           std::size_t* ground_points = nullptr);

ClusterSegmentation segmentByClusters(const PointCloud& sweep,
                                      const ClusterSegmenterConfig& config = {});

}  // namespace lidar_completion

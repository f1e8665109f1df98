#pragma once
/// Between the package's clouds and PCL's (library lidar_completion_pcl), for stacks that hold
/// pcl::PointCloud, and PCL's ground plane and Euclidean clusters as the reference the cluster
/// segmenter (core/segmentation.h) is tested and benchmarked against. Points are copied as they
/// are, non-finite ones included (a PCL cloud that is not dense keeps NaN rows; the completion
/// pipeline rejects them with a status, PCL filters skip them).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <vector>

#include "lidar_completion/core/point_cloud.h"
#include "lidar_completion/core/segmentation.h"

namespace lidar_completion {

pcl::PointCloud<pcl::PointXYZ> toPcl(const PointCloud& cloud);
/// With intensity per point; throws InvalidInput when the sizes differ.
pcl::PointCloud<pcl::PointXYZI> toPcl(const PointCloud& cloud, const std::vector<float>& intensity);
PointCloud fromPcl(const pcl::PointCloud<pcl::PointXYZ>& cloud);
PointCloud fromPcl(const pcl::PointCloud<pcl::PointXYZI>& cloud, std::vector<float>* intensity);

/// PCL's ground plane for a sweep with the segmenter's settings: SACSegmentation, RANSAC,
/// SACMODEL_PERPENDICULAR_PLANE about +z within max_ground_slope_deg, distance threshold
/// ground_distance, ground_iterations iterations, among the finite points lower than
/// ground_search_height. Returns (n, d) with n up, or nothing found as {0, 0, 0, 0}.
Eigen::Vector4d pclGroundPlane(const PointCloud& sweep, const ClusterSegmenterConfig& config);

/// PCL's EuclideanClusterExtraction (KdTree search) of `cloud` with the segmenter's
/// cluster_tolerance, min_cluster_points and max_cluster_points: clusters as increasing index
/// lists, largest first (as euclideanClusters returns them).
std::vector<std::vector<std::int64_t>> pclEuclideanClusters(const PointCloud& cloud,
                                                            const ClusterSegmenterConfig& config);

}  // namespace lidar_completion

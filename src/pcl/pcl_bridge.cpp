#include "lidar_completion/pcl/pcl_bridge.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace lidar_completion {
namespace {

bool allFinite(const PointCloud& cloud) {
  return std::all_of(cloud.begin(), cloud.end(), [](const auto& p) { return p.allFinite(); });
}

}  // namespace

pcl::PointCloud<pcl::PointXYZ> toPcl(const PointCloud& cloud) {
  pcl::PointCloud<pcl::PointXYZ> out;
  out.reserve(cloud.size());
  for (const auto& p : cloud) {
    out.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                static_cast<float>(p.z())));
  }
  out.is_dense = allFinite(cloud);
  return out;
}

pcl::PointCloud<pcl::PointXYZI> toPcl(const PointCloud& cloud,
                                      const std::vector<float>& intensity) {
  if (intensity.size() != cloud.size()) {
    throw InvalidInput("toPcl: " + std::to_string(intensity.size()) + " intensities for " +
                       std::to_string(cloud.size()) + " points");
  }
  pcl::PointCloud<pcl::PointXYZI> out;
  out.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    pcl::PointXYZI p;
    p.x = static_cast<float>(cloud[i].x());
    p.y = static_cast<float>(cloud[i].y());
    p.z = static_cast<float>(cloud[i].z());
    p.intensity = intensity[i];
    out.push_back(p);
  }
  out.is_dense = allFinite(cloud);
  return out;
}

PointCloud fromPcl(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  PointCloud out;
  out.reserve(cloud.size());
  for (const auto& p : cloud)
    out.emplace_back(p.x, p.y, p.z);
  return out;
}

PointCloud fromPcl(const pcl::PointCloud<pcl::PointXYZI>& cloud, std::vector<float>* intensity) {
  PointCloud out;
  out.reserve(cloud.size());
  if (intensity)
    intensity->clear();
  for (const auto& p : cloud) {
    out.emplace_back(p.x, p.y, p.z);
    if (intensity)
      intensity->push_back(p.intensity);
  }
  return out;
}

Eigen::Vector4d pclGroundPlane(const PointCloud& sweep, const ClusterSegmenterConfig& config) {
  auto low = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : sweep) {
    if (p.allFinite() && p.z() < config.ground_search_height)
      low->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())));
  }
  if (low->size() < 3)
    return Eigen::Vector4d::Zero();
  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setAxis(Eigen::Vector3f::UnitZ());
  sac.setEpsAngle(config.max_ground_slope_deg * M_PI / 180);
  sac.setDistanceThreshold(config.ground_distance);
  sac.setMaxIterations(config.ground_iterations);
  sac.setOptimizeCoefficients(false);  // as ours: the best sample's plane, not a refit
  sac.setInputCloud(low);
  pcl::ModelCoefficients coefficients;
  pcl::PointIndices inliers;
  sac.segment(inliers, coefficients);
  if (inliers.indices.empty() || coefficients.values.size() != 4)
    return Eigen::Vector4d::Zero();
  Eigen::Vector4d plane(coefficients.values[0], coefficients.values[1], coefficients.values[2],
                        coefficients.values[3]);
  plane /= plane.head<3>().norm();
  return plane.z() < 0 ? Eigen::Vector4d(-plane) : plane;
}

std::vector<std::vector<std::int64_t>> pclEuclideanClusters(const PointCloud& cloud,
                                                            const ClusterSegmenterConfig& config) {
  auto points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>(toPcl(cloud));
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(points);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(config.cluster_tolerance);
  extraction.setMinClusterSize(static_cast<int>(config.min_cluster_points));
  extraction.setMaxClusterSize(static_cast<int>(config.max_cluster_points));
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(points);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  std::vector<std::vector<std::int64_t>> clusters;
  for (const auto& c : found) {
    std::vector<std::int64_t> ids(c.indices.begin(), c.indices.end());
    std::sort(ids.begin(), ids.end());
    clusters.push_back(std::move(ids));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace lidar_completion

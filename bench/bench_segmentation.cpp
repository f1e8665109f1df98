// The cluster segmenter's ground plane and Euclidean clusters against PCL's (SACSegmentation,
// EuclideanClusterExtraction with a KdTree) on the same simulated sweeps, in the same run (not a
// test; docs/BENCHMARKS.md). Usage: bench_segmentation [--source flightgear] [--frames 10]
//        [--seed 5] [--catalogue config/meshes.yaml]
// Prints one JSON object: per stage the median ms of ours and PCL's, the ratio, and how many of
// PCL's clusters are exactly ours; and the whole segmenter with whole-vehicle boxes (the default)
// against the smallest boxes.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <set>

#include "lidar_completion/core/latency_summary.h"
#include "lidar_completion/core/nearest_neighbor.h"
#include "lidar_completion/core/segmentation.h"
#include "lidar_completion/pcl/pcl_bridge.h"
#include "lidar_completion/sim/drive.h"

namespace lc = lidar_completion;

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double median(const std::vector<double>& v) {
  return lc::summarize(v).p50;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Ground plane and Euclidean clusters: ours against PCL's on the same sweeps"};
  lc::MeshLibraryConfig library;
  library.catalogue = std::string(LC_SOURCE_DIR) + "/config/meshes.yaml";
  std::string source = "opencity";
  lc::DriveConfig drive_config;
  drive_config.frames = 10;
  drive_config.seed = 5;
  drive_config.clutter = true;
  app.add_option("--source", source, "mesh source (opencity, flightgear, torcs)");
  app.add_option("--frames", drive_config.frames, "sweeps");
  app.add_option("--seed", drive_config.seed, "drive seed");
  CLI11_PARSE(app, argc, argv);
  library.sources = {source};
  const lc::MeshLibrary meshes = lc::MeshLibrary::load(library);
  std::vector<const lc::LibraryMesh*> list;
  for (const auto& m : meshes.meshes())
    list.push_back(&m);
  const lc::DriveSimulator drive(
      list,
      lc::loadLaserCalibration(std::string(LC_SOURCE_DIR) +
                               "/config/sensors/hdl64e_s2.1_calibration.json"),
      drive_config);
  const lc::ClusterSegmenterConfig config;
  lc::ClusterSegmenterConfig smallest_boxes = config;  // the segmenter before session 19
  smallest_boxes.vehicle_boxes = false;
  std::vector<double> ground_ours, ground_pcl, cluster_ours, cluster_pcl, full_ours, full_smallest,
      cluster_search;
  std::size_t pcl_clusters = 0, identical = 0, points = 0, same_as_search = 0;
  double worst_angle_deg = 0;
  for (std::size_t k = 0; k < drive.frameCount(); ++k) {
    const lc::PointCloud sweep = drive.frame(k).sweep.points;
    points += sweep.size();
    auto t0 = std::chrono::steady_clock::now();
    const lc::ClusterSegmentation ours = lc::segmentByClusters(sweep, config);
    full_ours.push_back(msSince(t0));
    t0 = std::chrono::steady_clock::now();
    lc::segmentByClusters(sweep, smallest_boxes);
    full_smallest.push_back(msSince(t0));
    lc::ClusterSegmentation ground;
    t0 = std::chrono::steady_clock::now();
    lc::fitGround(sweep, config, ground);
    ground_ours.push_back(msSince(t0));
    t0 = std::chrono::steady_clock::now();
    const Eigen::Vector4d pcl_plane = lc::pclGroundPlane(sweep, config);
    ground_pcl.push_back(msSince(t0));
    worst_angle_deg =
        std::max(worst_angle_deg,
                 std::acos(std::min(1.0, ground.ground_plane.head<3>().dot(pcl_plane.head<3>()))) *
                     180 / M_PI);
    const lc::PointCloud above = lc::clusteringInput(sweep, ours.ground_plane, config);
    t0 = std::chrono::steady_clock::now();
    const auto mine = lc::euclideanClusters(above, config.cluster_tolerance,
                                            config.min_cluster_points, config.max_cluster_points);
    cluster_ours.push_back(msSince(t0));
    t0 = std::chrono::steady_clock::now();  // the radius search it replaced (session 27)
    const auto by_search = lc::euclideanClustersByRadiusSearch(
        above, config.cluster_tolerance, config.min_cluster_points, config.max_cluster_points);
    cluster_search.push_back(msSince(t0));
    same_as_search += by_search == mine;
    t0 = std::chrono::steady_clock::now();
    const auto theirs = lc::pclEuclideanClusters(above, config);
    cluster_pcl.push_back(msSince(t0));
    const std::set<std::vector<std::int64_t>> mine_set(mine.begin(), mine.end());
    pcl_clusters += theirs.size();
    for (const auto& c : theirs)
      identical += mine_set.count(c);
  }
  std::cout << "{\"frames\": " << drive.frameCount() << ", \"source\": \"" << source
            << "\", \"points_per_sweep\": " << points / drive.frameCount()
            << ", \"ground_ms\": {\"ours\": " << median(ground_ours)
            << ", \"pcl\": " << median(ground_pcl)
            << ", \"pcl_over_ours\": " << median(ground_pcl) / median(ground_ours)
            << ", \"worst_normal_angle_deg\": " << worst_angle_deg << "}"
            << ", \"clusters_ms\": {\"ours\": " << median(cluster_ours)
            << ", \"pcl\": " << median(cluster_pcl)
            << ", \"pcl_over_ours\": " << median(cluster_pcl) / median(cluster_ours)
            << ", \"pcl_clusters\": " << pcl_clusters << ", \"identical\": " << identical
            << ", \"radius_search\": " << median(cluster_search)
            << ", \"radius_search_over_ours\": " << median(cluster_search) / median(cluster_ours)
            << ", \"sweeps_identical_to_radius_search\": " << same_as_search << "}"
            << ", \"segment_by_clusters_ms\": " << median(full_ours)
            << ", \"segment_by_clusters_smallest_boxes_ms\": " << median(full_smallest)
            << ", \"vehicle_boxes_over_smallest\": " << median(full_ours) / median(full_smallest)
            << "}\n";
  return 0;
}

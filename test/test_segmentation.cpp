// Tests of the cluster segmenter (core/segmentation.h): the vehicle score and its evidence,
// splitting merged clusters, PCL's ground plane and Euclidean clusters as the reference, and
// car precision/recall on a simulated drive with street clutter (opencity-data's cars).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "lidar_completion/core/nearest_neighbor.h"
#include "lidar_completion/core/segmentation.h"
#include "lidar_completion/pcl/pcl_bridge.h"
#include "lidar_completion/sim/drive.h"
#include "lidar_completion/sim/scene.h"
#include "lidar_completion/sim/segmenter_evaluation.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

const std::string kSource = LC_SOURCE_DIR;

std::vector<LaserCalibration> hdl64() {
  return loadLaserCalibration(kSource + "/config/sensors/hdl64e_s2.1_calibration.json");
}

const MeshLibrary& opencity() {
  static const MeshLibrary library = [] {
    MeshLibraryConfig config;
    config.catalogue = kSource + "/config/meshes.yaml";
    config.sources = {"opencity"};
    return MeshLibrary::load(config);
  }();
  return library;
}

std::vector<const LibraryMesh*> opencityMeshes() {
  std::vector<const LibraryMesh*> meshes;
  for (const auto& m : opencity().meshes())
    meshes.push_back(&m);
  return meshes;
}

/// A drive past opencity's cars with street clutter.
DriveSimulator clutteredDrive(std::size_t frames, std::uint64_t seed) {
  DriveConfig config;
  config.frames = frames;
  config.seed = seed;
  config.clutter = true;
  return DriveSimulator(opencityMeshes(), hdl64(), config);
}

ClusterEvidence carProfile() {
  ClusterEvidence e;
  e.length = 4.4;
  e.width = 1.7;
  e.height = 1.45;
  e.distance = 15;
  e.points = 400;
  e.point_ratio = 0.9;
  e.top_drop = 0.35;
  e.facing = 0.3;
  return e;
}

TEST(VehicleScore, ACarProfileScoresOneAndEachKindOfClutterLow) {
  EXPECT_DOUBLE_EQ(vehicleScore(carProfile()), 1.0);
  ClusterEvidence hedge = carProfile();  // a car-sized box with a flat top
  hedge.top_drop = 0.06;
  hedge.height = 1.3;
  EXPECT_LT(vehicleScore(hedge), 0.5);
  ClusterEvidence rear = hedge;  // ...but facing the sensor, car-wide: a car's rear
  rear.length = 1.8;
  rear.facing = 0.97;
  EXPECT_GT(vehicleScore(rear), 0.5);
  ClusterEvidence van = hedge;  // flat-topped and tall: a van
  van.height = 2.2;
  EXPECT_GT(vehicleScore(van), 0.5);
  ClusterEvidence fragment = carProfile();
  fragment.point_ratio = 0.03;
  EXPECT_DOUBLE_EQ(vehicleScore(fragment), 0.0);
  ClusterEvidence pedestrian = carProfile();
  pedestrian.length = 0.5;
  EXPECT_DOUBLE_EQ(vehicleScore(pedestrian), 0.0);
  ClusterEvidence facade = carProfile();
  facade.height = 4.0;
  EXPECT_DOUBLE_EQ(vehicleScore(facade), 0.0);
}

TEST(VehicleScore, ConfigRangesAreValidated) {
  VehicleScoreConfig c;
  EXPECT_NO_THROW(c.validate());
  c.min_length = 9;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.min_top_drop = 1.5;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.min_facing = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  ClusterSegmenterConfig s;
  s.min_vehicle_score = 1.5;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = {};
  s.split_levels = -1;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

TEST(VehicleScore, ExpectedPointsFollowTheSimulatorsTable) {
  EXPECT_NEAR(expectedCarPoints(12.5), 916, 1e-6);
  EXPECT_NEAR(expectedCarPoints(37.5), 49, 1e-6);
  EXPECT_NEAR(expectedCarPoints(60), 49, 1e-6);  // clamped
  for (double d = 5; d < 40; d += 0.5)
    EXPECT_GE(expectedCarPoints(d), expectedCarPoints(d + 0.5));
}

TEST(VehicleScore, EvidenceOfAStepProfileAndAFlatWall) {
  // Points on a car-like side outline (bonnet 0.9 m, roof 1.45 m over the middle, boot 1.0 m)
  // and on a flat 1.2 m wall of the same length, 15 m ahead along +x, ground at z = 0.
  PointCloud car, wall;
  for (double u = -2.2; u <= 2.2; u += 0.05) {
    const double top = std::abs(u) < 1.0 ? 1.45 : (u > 0 ? 0.9 : 1.0);
    for (double h = 0.3; h <= top; h += 0.1)
      car.emplace_back(15 + 0.8, u, h);
    for (double h = 0.3; h <= 1.2; h += 0.1)
      wall.emplace_back(15 + 0.8, u, h);
  }
  const Eigen::Vector4d ground(0, 0, 1, 0);
  const ClusterEvidence c = describeCluster(car, fitOrientedBox(car), ground);
  EXPECT_NEAR(c.top_drop, 1 - 0.9 / 1.45, 0.03);
  EXPECT_NEAR(c.facing, 1.0, 0.01);  // its length runs across the line of sight
  EXPECT_NEAR(c.height, 1.45, 0.06);
  const ClusterEvidence w = describeCluster(wall, fitOrientedBox(wall), ground);
  EXPECT_LT(w.top_drop, 0.02);
}

TEST(ClusterSegmenter, CarsParkedNoseToTailAreCutApartAndAHedgeIsNotACar) {
  const LidarSimulator lidar(hdl64(), LidarConfig{});
  const LibraryMesh& mesh = opencity().meshes()[0];
  StreetScene scene;
  const double gap = 0.1;  // closer than the cluster tolerance: one cluster before the split
  scene.addCar(mesh, 8, 5.5, 0, 0);
  scene.addCar(mesh, 8 + mesh.box.length + gap, 5.5, 0, 1);
  scene.addHedge(10, -7, 0, 6, 1.3, 0.9, 3);
  scene.addPedestrian(6, -4, 0.3);
  const Sweep sweep = lidar.sweep(scene.rays(), 2);
  ClusterSegmenterConfig config;
  std::size_t cars = 0, unknown = 0;
  for (const auto& s : segmentByClusters(sweep.points, config).segments) {
    if (s.vehicle) {
      ++cars;
      EXPECT_NEAR(s.box.center.y(), 5.5, 1.0);
      EXPECT_LT(s.box.length, mesh.box.length + 0.5);
    } else {
      ++unknown;
    }
  }
  EXPECT_EQ(cars, 2u);
  EXPECT_GE(unknown, 1u);   // the hedge (the pedestrian is too small to be a segment)
  config.split_levels = 0;  // without splitting the pair is one cluster, too long for a car
  std::size_t unsplit = 0;
  for (const auto& s : segmentByClusters(sweep.points, config).segments)
    unsplit += s.vehicle && std::abs(s.box.center.y() - 5.5) < 1.5;
  EXPECT_EQ(unsplit, 0u);
}

TEST(DriveClutter, AddsEveryKindWithoutChangingTheCars) {
  DriveConfig plain;
  plain.frames = 20;
  plain.seed = 4;
  DriveConfig cluttered = plain;
  cluttered.clutter = true;
  const DriveSimulator a(opencityMeshes(), hdl64(), plain), b(opencityMeshes(), hdl64(), cluttered);
  ASSERT_EQ(a.objects().size(), b.objects().size());
  for (std::size_t k = 0; k < a.objects().size(); ++k) {
    EXPECT_EQ(a.objects()[k].box_world.center, b.objects()[k].box_world.center);
    EXPECT_EQ(a.objects()[k].mesh, b.objects()[k].mesh);
  }
  EXPECT_TRUE(a.clutter().empty());
  std::set<std::string> kinds;
  for (const auto& c : b.clutter())
    kinds.insert(c.kind);
  EXPECT_EQ(kinds, (std::set<std::string>{"building", "garden_wall", "hedge", "pedestrian"}));
  const DriveSimulator again(opencityMeshes(), hdl64(), cluttered);
  ASSERT_EQ(again.clutter().size(), b.clutter().size());
  EXPECT_EQ(again.frame(3).sweep.points, b.frame(3).sweep.points);
  EXPECT_GT(b.frame(3).sweep.points.size(), a.frame(3).sweep.points.size());
}

TEST(ClusterSegmenter, PclsGroundPlaneAndClustersAreTheReference) {
  const DriveSimulator drive = clutteredDrive(12, 5);
  const ClusterSegmenterConfig seg;
  for (std::size_t k : {0u, 11u}) {
    const Sweep sweep = drive.frame(k).sweep;
    const ClusterSegmentation ours = segmentByClusters(sweep.points, seg);
    const Eigen::Vector4d pcl_plane = pclGroundPlane(sweep.points, seg);
    ASSERT_TRUE(ours.ground_found);
    ASSERT_GT(pcl_plane.head<3>().norm(), 0.5) << "PCL found no plane";
    const double angle =
        std::acos(std::min(1.0, ours.ground_plane.head<3>().dot(pcl_plane.head<3>())));
    EXPECT_LT(angle * 180 / M_PI, 1.0);
    EXPECT_NEAR(ours.ground_plane[3], pcl_plane[3], 0.05);
    // The clusters of the segmenter's own input, ours against PCL's.
    const PointCloud above = clusteringInput(sweep.points, ours.ground_plane, seg);
    const auto mine = euclideanClusters(above, seg.cluster_tolerance, seg.min_cluster_points,
                                        seg.max_cluster_points);
    const auto theirs = pclEuclideanClusters(above, seg);
    ASSERT_GT(theirs.size(), 5u);
    // PCL searches in float: a pair at the tolerance to within float rounding may link in one
    // and not the other. Every cluster of PCL's must be one of ours, but for such ties.
    std::set<std::vector<std::int64_t>> mine_set(mine.begin(), mine.end());
    std::size_t same = 0;
    for (const auto& c : theirs)
      same += mine_set.count(c);
    EXPECT_GE(same, theirs.size() - 1) << "of " << theirs.size() << " PCL clusters";
    EXPECT_NEAR(static_cast<double>(mine.size()), static_cast<double>(theirs.size()), 1.0);
  }
}

TEST(ClusterSegmenter, KeepsCarsAndNotClutterOnASimulatedDrive) {
  // opencity's four cars (the CI library): docs/DATA.md reports the reviewed library's test
  // meshes (precision and recall >= 0.9 within 30 m); these toy-scale models score lower.
  const DriveSimulator drive = clutteredDrive(20, 3);
  ClusterSegmenterConfig segmenter;
  const SegmenterEvaluation scored = evaluateClusterSegmenter(drive, 0, 20, segmenter);
  segmenter.min_vehicle_score = 0;  // every vehicle-sized cluster a car: the old segmenter
  const SegmenterEvaluation all = evaluateClusterSegmenter(drive, 0, 20, segmenter);
  std::printf("within 30 m: precision %.3f recall %.3f (every cluster: %.3f %.3f)\n",
              scored.total.precision(), scored.total.recall(), all.total.precision(),
              all.total.recall());
  ASSERT_GT(scored.total.cars_visible, 200u);
  EXPECT_GE(scored.total.precision(), 0.9);
  EXPECT_GE(scored.total.recall(), 0.75);  // 0.80 measured
  EXPECT_GT(scored.total.precision(), all.total.precision() + 0.03);
  std::size_t hedges_called_cars = 0;  // within the 30 m scored
  for (const auto& s : scored.segments)
    hedges_called_cars += s.truth == "hedge" && s.vehicle && s.evidence.distance < 30;
  std::size_t hedges = 0;
  for (const auto& s : all.segments)
    hedges += s.truth == "hedge" && s.evidence.distance < 30;
  EXPECT_GT(hedges, 10u);
  EXPECT_LT(hedges_called_cars, hedges / 3);
}

/// The 75th percentile of the xy distances of the car segments' box centres from their cars'
/// true centres: a quarter of the cars are seen from one side or in part.
double centreErrorP75(const DriveSimulator& drive, bool vehicle_boxes) {
  ClusterSegmenterConfig segmenter;
  segmenter.vehicle_boxes = vehicle_boxes;
  std::vector<double> errors;
  evaluateClusterSegmenter(drive, 0, drive.frameCount(), segmenter, {},
                           [&](const DriveFrame& frame, const ClusterSegmentation& segmentation,
                               const std::vector<SegmentRecord>& added) {
                             for (const auto& r : added) {
                               if (r.truth != "car" || !r.vehicle)
                                 continue;
                               const BoxError e = boxError(
                                   segmentation.segments[static_cast<std::size_t>(r.segment)].box,
                                   frame.objects[static_cast<std::size_t>(r.car)].box);
                               errors.push_back(std::hypot(e.along, e.across));
                             }
                           });
  EXPECT_GT(errors.size(), 60u);
  std::sort(errors.begin(), errors.end());
  std::printf("centre errors (m): p50 %.3f p75 %.3f p90 %.3f mean %.3f\n",
              errors[errors.size() / 2], errors[errors.size() * 3 / 4],
              errors[errors.size() * 9 / 10],
              std::accumulate(errors.begin(), errors.end(), 0.0) / errors.size());
  return errors[errors.size() * 3 / 4];
}

TEST(ClusterSegmenter, VehicleBoxesAreCloserToTheCarsThanTheSmallestBoxes) {
  // The smallest box around a one-sided view sits on the seen flank; the whole-vehicle box is
  // grown into the hidden side (core/vehicle_box.h). The reviewed library's figures are in
  // docs/DATA.md; opencity's toy cars here.
  const DriveSimulator drive = clutteredDrive(6, 3);
  const double tight = centreErrorP75(drive, false);
  const double whole = centreErrorP75(drive, true);
  EXPECT_LT(whole, 0.8 * tight);
}

TEST(ClusterSegmenter, OcclusionAwareLengthsChangeOnlyTheShortBoxes) {
  // The option asks the sweep's free space where a short car may continue: the segments, their
  // scores and every box seen at least min_seen_length long stay; some short ones change.
  const DriveSimulator drive = clutteredDrive(6, 3);
  ClusterSegmenterConfig plain, aware;
  aware.vehicle_box.occlusion_aware_length = true;
  std::size_t vehicles = 0, changed = 0;
  for (std::size_t k = 0; k < drive.frameCount(); ++k) {
    const PointCloud sweep = drive.frame(k).sweep.points;
    const ClusterSegmentation a = segmentByClusters(sweep, plain);
    const ClusterSegmentation b = segmentByClusters(sweep, aware);
    ASSERT_EQ(a.segments.size(), b.segments.size());
    for (std::size_t i = 0; i < a.segments.size(); ++i) {
      const Segment &s = a.segments[i], &t = b.segments[i];
      ASSERT_EQ(s.indices, t.indices);
      EXPECT_EQ(s.vehicle_score, t.vehicle_score);
      EXPECT_NEAR(s.box.width, t.box.width, 1e-12);
      EXPECT_NEAR(s.box.yaw, t.box.yaw, 1e-12);
      if (!s.vehicle)
        continue;
      ++vehicles;
      if (std::abs(s.box.length - t.box.length) > 1e-9) {
        ++changed;
        EXPECT_NEAR(s.box.length, plain.vehicle_box.prior_length, 1e-9) << "only grown ones";
        EXPECT_GE(t.box.length, aware.vehicle_box.min_whole_length);
      }
    }
  }
  EXPECT_GT(vehicles, 20u);
  EXPECT_GT(changed, 0u);
  EXPECT_LT(changed, vehicles);
}

TEST(ClusterSegmenter, BoxErrorsAreMeasuredInTheTrueBoxsAxes) {
  // A car 10 m to the left heading +x; the fit 0.3 m further left, 0.2 m ahead, turned by 180
  // degrees and 2 degrees more, 0.5 m short.
  OrientedBox truth;
  truth.center = {0, 10, 0};
  truth.length = 4.5;
  truth.yaw = 0;
  OrientedBox fitted = truth;
  fitted.center += Eigen::Vector3d(0.2, 0.3, 0);
  fitted.yaw = M_PI + 2 * M_PI / 180;
  fitted.length = 4.0;
  const BoxError e = boxError(fitted, truth);
  EXPECT_NEAR(e.along, 0.2, 1e-12);
  EXPECT_NEAR(e.across, 0.3, 1e-12);  // away from the sensor at the origin
  EXPECT_NEAR(e.yaw_deg, 2, 1e-9);
  EXPECT_TRUE(e.reversed);
  EXPECT_NEAR(e.length, -0.5, 1e-12);
  truth.center.y() = -10;  // the same offset now points towards the sensor
  fitted.center = truth.center + Eigen::Vector3d(0.2, 0.3, 0);
  EXPECT_NEAR(boxError(fitted, truth).across, -0.3, 1e-12);
  fitted.yaw = 0;
  EXPECT_FALSE(boxError(fitted, truth).reversed);
}

TEST(ClusterSegmenter, VehicleBoxSettingsAreValidatedByName) {
  ClusterSegmenterConfig config;
  config.vehicle_box.prior_width = 0;
  const std::string error = test::validationError(config);
  EXPECT_NE(error.find("prior_width"), std::string::npos) << (error.empty() ? "accepted" : error);
}

}  // namespace
}  // namespace lidar_completion

// The data layer: canonical frame and box fit, the ray caster on analytic scenes, the HDL-64E
// calibration, meshes from the small opencity-data package, scenes and data sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "lidar_completion/core/io.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/core/nearest_neighbor.h"
#include "lidar_completion/core/segmentation.h"
#include "lidar_completion/sim/dataset.h"
#include "lidar_completion/sim/odometry.h"
#include "lidar_completion/sim/visible_surface.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;
const std::string kSource = LC_SOURCE_DIR;

// ---- canonical frame ----------------------------------------------------------------------

TEST(CanonicalFrame, RoundTripAndPcnConventions) {
  OrientedBox box;
  box.center = {12.0, -3.0, -0.9};
  box.length = 4.5;
  box.width = 1.8;
  box.height = 1.5;
  box.yaw = 0.7;
  const CanonicalFrame frame = CanonicalFrame::fromBox(box);
  EXPECT_NEAR(frame.scale(), 4.5, 1e-12);
  EXPECT_NEAR(frame.yaw(), 0.7, 1e-12);
  std::mt19937 rng(test::testSeed(3));
  const PointCloud cloud = test::randomCloud(rng, 100, 5.0);
  const PointCloud back = frame.fromCanonical(frame.toCanonical(cloud));
  for (std::size_t i = 0; i < cloud.size(); ++i)
    EXPECT_NEAR((back[i] - cloud[i]).norm(), 0.0, 1e-12);
  // Corners map to +-0.5 along x (length 1), up becomes +y.
  const BoxCorners corners = box.corners();
  EXPECT_NEAR(frame.toCanonical(corners[0]).x(), -0.5, 1e-12);
  EXPECT_NEAR(frame.toCanonical(corners[3]).x(), 0.5, 1e-12);
  EXPECT_NEAR(frame.toCanonical(corners[4]).y(), 1.5 / 4.5 / 2, 1e-12);
  EXPECT_NEAR(frame.toCanonical(corners[0]).y(), -1.5 / 4.5 / 2, 1e-12);
  const OrientedBox recovered = OrientedBox::fromCorners(corners);
  EXPECT_NEAR(recovered.yaw, 0.7, 1e-12);
  EXPECT_NEAR(recovered.width, 1.8, 1e-12);
  EXPECT_NEAR((recovered.center - box.center).norm(), 0.0, 1e-12);
  BoxCorners flat = corners;
  for (auto& c : flat)
    c = corners[0];
  EXPECT_THROW(CanonicalFrame::fromCorners(flat), InvalidInput);
  // The proportions a box_input network is told: width and height over the length.
  const BoxProportions p = BoxProportions::ofCorners(corners);
  EXPECT_NEAR(p.width, 1.8 / 4.5, 1e-12);
  EXPECT_NEAR(p.height, 1.5 / 4.5, 1e-12);
  EXPECT_TRUE(p.usable());
  EXPECT_THROW(BoxProportions::ofCorners(flat), InvalidInput);
  // Without a box: the canonical points' extents (width mirrored about z = 0), never 0.
  const BoxProportions own = BoxProportions::ofCanonicalPoints({{0, -0.1, 0.05}, {0.3, 0.2, 0.15}});
  EXPECT_NEAR(own.width, 0.3, 1e-12);
  EXPECT_NEAR(own.height, 0.3, 1e-12);
  EXPECT_NEAR(BoxProportions::ofCanonicalPoints({{0, 0, 0}}).width, 1e-3, 1e-15);
  EXPECT_THROW(BoxProportions::ofCanonicalPoints({}), InvalidInput);
  EXPECT_FALSE((BoxProportions{0.4, std::nan("")}).usable());
}

TEST(CanonicalFrame, BoxContainmentAndCrop) {
  OrientedBox box;
  box.length = 4;
  box.width = 2;
  box.height = 1;
  box.yaw = M_PI / 2;  // length along world y
  EXPECT_TRUE(box.contains({0, 1.9, 0}));
  EXPECT_FALSE(box.contains({1.9, 0, 0}));
  EXPECT_TRUE(box.contains({1.05, 0, 0}, 0.1));
  EXPECT_EQ(cropToBox({{0, 0, 0}, {0, 3, 0}, {0, 1, 0.4}}, box).size(), 2u);
}

TEST(BoxCrop, ClearanceDropsPointsNearTheBottomFaceAndMarginGrowsTheCorners) {
  OrientedBox box;
  box.center = {10, 0, -1.23};  // bottom face at z = -1.73, the road under a KITTI sensor
  box.length = 4;
  box.width = 2;
  box.height = 1;
  const PointCloud points = {{10, 0, -1.73}, {10, 0, -1.70}, {10, 0, -1.60}, {12.1, 1.1, -0.62}};
  EXPECT_EQ(cropToBox(points, box).size(), 3u);  // PCN: the road point and the tyre bottom too
  EXPECT_EQ(cropToBox(points, box, BoxCrop{0.0, 0.05}).size(), 1u);
  // A point at a corner of the grown box is kept (the bounding radius grows by margin * sqrt 3).
  const auto segments = segmentByBoxes(points, {box}, BoxCrop{0.15, 0.05});
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].indices, (std::vector<std::int64_t>{2, 3}));
  for (const BoxCrop bad : {BoxCrop{-0.1, 0.0}, BoxCrop{0.0, -0.01}, BoxCrop{0.0, NAN}}) {
    try {
      bad.validate();
      ADD_FAILURE() << "accepted a bad box crop";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad.margin < 0 ? "margin" : "ground_clearance"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(BoxFit, RecoversARotatedBoxUpTo180Degrees) {
  std::mt19937 rng(test::testSeed(5));
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  OrientedBox truth;
  truth.center = {8, 4, -1};
  truth.length = 4.4;
  truth.width = 1.9;
  truth.height = 1.4;
  truth.yaw = 0.4;
  PointCloud cloud;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d local(u(rng) * truth.length, u(rng) * truth.width, u(rng) * truth.height);
    const double c = std::cos(truth.yaw), s = std::sin(truth.yaw);
    cloud.push_back(truth.center + Eigen::Vector3d(c * local.x() - s * local.y(),
                                                   s * local.x() + c * local.y(), local.z()));
  }
  const OrientedBox fit = fitOrientedBox(cloud);
  EXPECT_NEAR(std::abs(std::remainder(fit.yaw - truth.yaw, M_PI)), 0.0, 0.01);
  EXPECT_NEAR(fit.length, truth.length, 0.05);
  EXPECT_NEAR(fit.width, truth.width, 0.05);
  EXPECT_NEAR(fit.height, truth.height, 0.05);
  EXPECT_NEAR((fit.center - truth.center).norm(), 0.0, 0.05);
  EXPECT_NO_THROW(fitOrientedBox({{1, 2, 3}}));  // one point: a tiny box, not a crash
  EXPECT_THROW(fitOrientedBox({}), InvalidInput);
}

TEST(RealScans, CanonicalisedTheyHaveACarsProportions) {
  // The PCN demo car is already canonical: unit length along x, a car's height and width.
  if (const std::string path = test::realScan("pcn_demo_car.pcd"); !path.empty()) {
    const AxisAlignedBox a = boundingBox(loadPointCloud(path));
    EXPECT_NEAR(a.extent().x(), 1.0, 0.15);
    EXPECT_GT(a.extent().y(), 0.15);
    EXPECT_LT(a.extent().y(), 0.45);
  } else {
    std::cout << "[ note ] pcn_demo_car.pcd not found (../shared/data/real): its check skipped\n";
  }
  // pcl_car6 is a raw sensor-frame segment that holds two cars parked side by side (seen on a
  // top view), joined by a thin line of points, so Euclidean clustering does not part them (it
  // gives one cluster from 0.15 m up). Split the pair at the emptiest strip across its box, fit
  // each car's box and canonicalise it.
  const PointCloud car6 = loadPointCloud(test::realScan("pcl_car6.pcd"));
  const OrientedBox pair = fitOrientedBox(car6);
  const double bin = 0.05;
  const int bins = static_cast<int>(pair.width / bin) + 1;
  std::vector<int> histogram(static_cast<std::size_t>(bins), 0);
  for (const auto& p : car6) {
    ++histogram[static_cast<std::size_t>(
        std::min(bins - 1, static_cast<int>((pair.toBox(p).y() + pair.width / 2) / bin)))];
  }
  int gap = bins / 3;
  for (int b = bins / 3; b < 2 * bins / 3; ++b) {
    if (histogram[static_cast<std::size_t>(b)] < histogram[static_cast<std::size_t>(gap)])
      gap = b;
  }
  const double cut = -pair.width / 2 + (gap + 0.5) * bin;
  for (int side = 0; side < 2; ++side) {
    PointCloud car;
    for (const auto& p : car6) {
      if ((pair.toBox(p).y() > cut) == (side == 1))
        car.push_back(p);
    }
    ASSERT_GT(car.size(), 2000u);
    const OrientedBox box = fitOrientedBox(car);
    SCOPED_TRACE(std::to_string(box.length) + " x " + std::to_string(box.width) + " x " +
                 std::to_string(box.height));
    const AxisAlignedBox c = boundingBox(CanonicalFrame::fromBox(box).toCanonical(car));
    EXPECT_NEAR(c.extent().x(), 1.0, 1e-9);
    // A car: 3.5-5.8 m long, 1.8-3 times as long as wide, 0.22-0.45 of its length high.
    EXPECT_GT(box.length, 3.5);
    EXPECT_LT(box.length, 5.8);
    EXPECT_GT(box.length / box.width, 1.8);
    EXPECT_LT(box.length / box.width, 3.0);
    EXPECT_GT(c.extent().y(), 0.22);
    EXPECT_LT(c.extent().y(), 0.45);
  }
}

TEST(Clustering, SeparatesAndDropsBySize) {
  PointCloud cloud;
  for (int i = 0; i < 50; ++i)
    cloud.push_back({0.05 * i, 0, 0});  // a 2.45 m line
  for (int i = 0; i < 30; ++i)
    cloud.push_back({10 + 0.05 * i, 0, 0});  // another, 7.5 m away
  cloud.push_back({-20, 0, 0});              // a lone point
  const auto clusters = euclideanClusters(cloud, 0.1, 2);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].size(), 50u);
  EXPECT_EQ(clusters[1].size(), 30u);
  EXPECT_EQ(euclideanClusters(cloud, 0.1, 1).size(), 3u);
  EXPECT_EQ(euclideanClusters(cloud, 0.1, 2, 40).size(), 1u);
  EXPECT_TRUE(euclideanClusters({}, 0.1).empty());
  EXPECT_THROW(euclideanClusters(cloud, 0.0), InvalidInput);
}

// The cell clustering gives the radius search's clusters exactly, in the same order: random
// clouds whose pairs sit at every distance around the tolerance, equal-size ties, points on cell
// borders, a tolerance too small for the cloud's extent (the fallback), non-finite input.
TEST(Clustering, CellsGiveTheRadiusSearchsClustersExactly) {
  std::mt19937 rng(test::testSeed(21));
  for (const double tolerance : {0.05, 0.3, 0.5, 1.7}) {
    for (const std::size_t n : {1u, 2u, 200u, 3000u}) {
      SCOPED_TRACE("tolerance " + std::to_string(tolerance) + ", " + std::to_string(n) + " points");
      PointCloud cloud = test::randomCloud(rng, n, 4.0);
      for (std::size_t i = 0; i + 1 < n; i += 7)  // pairs just inside and just outside
        cloud[i + 1] = cloud[i] + Eigen::Vector3d(tolerance * (i % 2 ? 0.999999 : 1.000001), 0, 0);
      for (std::size_t i = 3; i < n; i += 11)  // on cell borders
        cloud[i].x() = tolerance / std::sqrt(3.0) * (1 - 1e-6) * static_cast<double>(i % 5);
      for (const std::size_t min_size : {1u, 3u})
        EXPECT_EQ(euclideanClusters(cloud, tolerance, min_size, 500),
                  euclideanClustersByRadiusSearch(cloud, tolerance, min_size, 500));
    }
  }
  const PointCloud ties{{0, 0, 0}, {5, 0, 0}, {0.1, 0, 0}, {5.1, 0, 0}, {9, 9, 9}};
  EXPECT_EQ(euclideanClusters(ties, 0.2),
            (std::vector<std::vector<std::int64_t>>{{0, 2}, {1, 3}, {4}}));
  const PointCloud far{{-3e5, 0, 0}, {-3e5 + 0.5e-6, 0, 0}, {3e5, 0, 0}};
  EXPECT_EQ(euclideanClusters(far, 1e-6), euclideanClustersByRadiusSearch(far, 1e-6));
  EXPECT_EQ(euclideanClusters(far, 1e-6).size(), 2u);
  EXPECT_THROW(euclideanClusters({{0, 0, 0}, {std::nan(""), 0, 0}}, 0.5), InvalidInput);
}

// ---- ray casting --------------------------------------------------------------------------

TEST(RayScene, AnalyticPlaneAndBoxHits) {
  RayScene scene;
  const auto ground = scene.addGround(-1.73);
  const auto box = scene.add(boxMesh({5, -1, -1.73}, {7, 1, 0.27}), 0.6f);
  scene.commit();
  // Straight down onto the plane.
  auto hit = scene.cast({0, 0, 0}, {0, 0, -1}, 100);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.distance, 1.73, 1e-5);
  EXPECT_EQ(hit.label, ground);
  // 10 degrees down: 1.73 / sin(10 deg).
  const double e = 10 * M_PI / 180;
  hit = scene.cast({0, 0, 0}, {-std::cos(e), 0, -std::sin(e)}, 100);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.distance, 1.73 / std::sin(e), 1e-4);
  // Forward onto the box face at x = 5, normal along -x.
  hit = scene.cast({0, 0, 0}, {1, 0, 0}, 100);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.distance, 5.0, 1e-5);
  EXPECT_EQ(hit.label, box);
  EXPECT_NEAR(std::abs(hit.normal.x()), 1.0, 1e-6);
  // Over the box top (z = 0.27 at x = 5..7): a ray rising 5 degrees misses everything.
  hit = scene.cast({0, 0, 0}, {std::cos(0.087), 0, std::sin(0.087)}, 100);
  EXPECT_FALSE(hit.hit);
  // Beyond max range: no hit.
  EXPECT_FALSE(scene.cast({0, 0, 0}, {1, 0, 0}, 4.0).hit);
}

TEST(Lidar, CalibrationOfTheHdl64e) {
  const auto lasers =
      loadLaserCalibration(kSource + "/config/sensors/hdl64e_s2.1_calibration.json");
  ASSERT_EQ(lasers.size(), 64u);
  double lo = 1, hi = -1;
  for (const auto& l : lasers) {
    lo = std::min(lo, l.elevation);
    hi = std::max(hi, l.elevation);
  }
  EXPECT_NEAR(lo * 180 / M_PI, -24.85, 0.05);
  EXPECT_NEAR(hi * 180 / M_PI, 4.97, 0.05);
  const fs::path bad = fs::temp_directory_path() / "lc_bad_calibration.json";
  std::ofstream(bad) << "{\"lasers\": [{\"rot_correction\": 0.1}]}";
  EXPECT_THROW(loadLaserCalibration(bad.string()), std::runtime_error);
  std::ofstream(bad) << "not json";
  EXPECT_THROW(loadLaserCalibration(bad.string()), std::runtime_error);
  EXPECT_THROW(loadLaserCalibration("/nonexistent.json"), std::runtime_error);
}

TEST(Lidar, SweepOfAFlatGroundMatchesGeometry) {
  const auto lasers =
      loadLaserCalibration(kSource + "/config/sensors/hdl64e_s2.1_calibration.json");
  LidarConfig config;
  config.range_noise_sigma = 0;
  config.dropout = 0;
  config.azimuth_steps = 360;
  config.num_threads = 2;
  const LidarSimulator sim(lasers, config);
  RayScene scene;
  scene.addGround(-1.73);
  scene.commit();
  const Sweep sweep = sim.sweep(scene, 1);
  // Every downward laser hits the ground within range; upward ones see nothing.
  std::size_t downward = 0;
  for (const auto& l : lasers)
    downward += std::sin(l.elevation) < -1.73 / 120.0;
  EXPECT_EQ(sweep.points.size(), downward * 360);
  for (const auto& p : sweep.points)
    ASSERT_NEAR(p.z(), -1.73, 1e-4);
  // Noise and dropout are a function of the seed only: threads do not matter, sectors agree.
  config.range_noise_sigma = 0.02;
  config.dropout = 0.1;
  config.num_threads = 1;
  const LidarSimulator noisy1(lasers, config);
  config.num_threads = 2;
  const LidarSimulator noisy2(lasers, config);
  const Sweep a = noisy1.sweep(scene, 7), b = noisy2.sweep(scene, 7);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i)
    ASSERT_EQ(a.points[i], b.points[i]);
  const double kept = static_cast<double>(a.points.size()) / (downward * 360.0);
  EXPECT_NEAR(kept, 0.9, 0.02);
  const Sweep sector = noisy1.sector(scene, -0.3, 0.3, 7);
  std::set<std::pair<double, double>> full;
  for (const auto& p : a.points)
    full.insert({p.x(), p.y()});
  ASSERT_GT(sector.points.size(), 0u);
  for (const auto& p : sector.points)
    EXPECT_TRUE(full.count({p.x(), p.y()}));
}

// ---- meshes, scenes, data sets (opencity-data: 7.7 MB, in the package list) ------------------

MeshLibrary opencity() {
  MeshLibraryConfig config;
  config.catalogue = kSource + "/config/meshes.yaml";
  config.sources = {"opencity"};
  return MeshLibrary::load(config);
}

TEST(MeshLibraryTest, CatalogueIsReviewedAndSplitByMesh) {
  std::vector<MeshSource> sources;
  std::vector<MeshEntry> entries;
  MeshLibrary::readCatalogue(kSource + "/config/meshes.yaml", sources, entries);
  EXPECT_GE(entries.size(), 40u);
  std::set<std::string> files;
  std::map<std::string, std::set<std::string>> classes_per_split;
  for (const auto& e : entries) {
    EXPECT_TRUE(files.insert(e.source + "/" + e.file).second) << e.file << " listed twice";
    classes_per_split[e.split].insert(e.object_class);
  }
  // Each id appears once (readCatalogue rejects duplicates), so no mesh is in two splits; every
  // class is in train and in test.
  for (const auto& c : objectClassNames()) {
    EXPECT_TRUE(classes_per_split["train"].count(c)) << c;
    EXPECT_TRUE(classes_per_split["test"].count(c)) << c;
  }
  const fs::path bad = fs::temp_directory_path() / "lc_bad_catalogue.yaml";
  std::ofstream(bad) << "sources: {a: {package: p, licence: l, root: r}}\nmeshes:\n"
                        "  - {id: x, source: a, file: f, class: car, split: train}\n"
                        "  - {id: x, source: a, file: g, class: car, split: test}\n";
  try {
    MeshLibrary::readCatalogue(bad.string(), sources, entries);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate id"), std::string::npos) << e.what();
  }
}

/// Writes `mesh` as a Wavefront OBJ (the format of Sweet Home 3D's catalogues).
void writeObj(const TriangleMesh& mesh, const fs::path& path) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path);
  for (const auto& v : mesh.vertices)
    out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : mesh.triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

TEST(MeshLibraryTest, ArchiveSourcesAreOptInUnzippedAndScaledToTheirLength) {
  // A zip catalogue "installed" under /tmp: a car-sized body in centimetres (y up, length along
  // file z) with a cabin block at the file's -z end, which the entry calls its front.
  const fs::path dir = fs::temp_directory_path() / "lc_archive_source";
  fs::remove_all(dir);
  TriangleMesh body = boxMesh({-90, 0, -230}, {90, 60, 230});
  body.append(boxMesh({-80, 60, -200}, {80, 140, -20}));
  writeObj(body, dir / "models/car/car.obj");
  writeObj(boxMesh({-100, 0, -250}, {100, 150, 250}), dir / "models/car/van.obj");
  writeObj(boxMesh({-100, -30, -200}, {100, 0, 200}), dir / "models/car/wheels.obj");
  const std::string zip = "cd " + (dir / "models").string() + " && python3 -m zipfile -c " +
                          (dir / "cat.sh3f").string() + " car";
  ASSERT_EQ(std::system(zip.c_str()), 0) << zip;
  const std::string root = dir.string().substr(1);  // relative to "/", as a package's root
  const fs::path catalogue = dir / "meshes.yaml";
  auto writeCatalogue = [&](const std::string& entry) {
    std::ofstream(catalogue) << "sources:\n  zipped: {package: none-such, licence: CC0, root: " +
                                    root +
                                    ", archive: cat.sh3f, up: +y, opt_in: true}\n"
                                    "meshes:\n  - {id: c, source: zipped, class: car, "
                                    "split: train, " +
                                    entry + "}\n";
  };
  writeCatalogue("file: car/car.obj, length_m: 4.5, front: -length");
  MeshLibraryConfig config;
  config.catalogue = catalogue.string();
  config.cache_dir = (dir / "cache").string();
  config.allow_download = false;
  // Opt-in: the default selection leaves it out.
  EXPECT_THROW(MeshLibrary::load(config), MeshError);
  config.sources = {"all"};
  const MeshLibrary library = MeshLibrary::load(config);
  ASSERT_EQ(library.meshes().size(), 1u);
  const LibraryMesh& m = library.meshes()[0];
  EXPECT_NEAR(m.box.length, 4.5, 1e-4);
  EXPECT_NEAR(m.box.width, 4.5 * 180 / 460, 1e-4);  // scaled uniformly
  EXPECT_NEAR(m.box.height, 4.5 * 140 / 460, 1e-4);
  EXPECT_TRUE(fs::exists(dir / "cache/meshes/zipped/unzipped/car/car.obj"));
  // The cabin was at the file's front (-z): it ends up ahead of the middle, at +x.
  double cabin_x = 0;
  int cabin = 0;
  for (const auto& v : m.mesh.vertices) {
    if (v.z() > 0.5 * m.box.height - 1e-3) {
      cabin_x += v.x();
      ++cabin;
    }
  }
  ASSERT_GT(cabin, 0);
  EXPECT_GT(cabin_x / cabin, 0.3);
  EXPECT_NE(nlohmann::json::parse(library.manifestJson())[0]["file"].get<std::string>().find(
                "cat.sh3f:car/car.obj"),
            std::string::npos);
  // Two meshes in one archive folder: one unzip pattern for the folder (a repeated pattern
  // made unzip fail). The van's wheels are a second file (`parts`), appended in the file frame.
  fs::remove_all(dir / "cache/meshes/zipped/unzipped");
  writeCatalogue(
      "file: car/car.obj, length_m: 4.5}\n  - {id: v, source: zipped, class: van, "
      "split: train, file: car/van.obj, parts: [car/wheels.obj], length_m: 5.0");
  const MeshLibrary two = MeshLibrary::load(config);
  ASSERT_EQ(two.meshes().size(), 2u);
  EXPECT_NEAR(two.meshes()[1].box.height, 5.0 * 180 / 500, 1e-4);
  EXPECT_NE(two.manifestJson().find("car/wheels.obj"), std::string::npos);
  // A member the archive lacks, and out-of-range keys, are errors that name what is wrong.
  auto loadError = [&](const std::string& entry) {
    writeCatalogue(entry);
    try {
      MeshLibrary::load(config);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(loadError("file: car/none.obj").find("none.obj"), std::string::npos);
  EXPECT_NE(loadError("file: car/car.obj, parts: [car/none.obj]").find("none.obj"),
            std::string::npos);
  EXPECT_NE(loadError("file: car/car.obj, parts: car/van.obj").find("parts must be a non-empty"),
            std::string::npos);
  EXPECT_NE(loadError("file: car/car.obj, parts: []").find("parts must be a non-empty"),
            std::string::npos);
  EXPECT_NE(loadError("file: car/car.obj, length_m: 45").find("length_m must be in [1, 10]"),
            std::string::npos);
  EXPECT_NE(loadError("file: car/car.obj, length_m: four").find("length_m must be in [1, 10]"),
            std::string::npos);
  EXPECT_NE(loadError("file: car/car.obj, front: +x").find("front must be +length or -length"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(MeshLibraryTest, OpencityCarsLoadIntoTheObjectFrame) {
  const MeshLibrary library = opencity();
  ASSERT_EQ(library.meshes().size(), 4u);
  for (const auto& m : library.meshes()) {
    SCOPED_TRACE(m.entry.id);
    const AxisAlignedBox b = m.mesh.bounds();
    EXPECT_NEAR(b.center().norm(), 0.0, 1e-5);
    EXPECT_GT(m.box.length, m.box.width);
    EXPECT_GT(m.box.length, 3.0);
    EXPECT_LT(m.box.length, 5.5);
    EXPECT_GT(m.box.height, 1.0);
    EXPECT_LT(m.box.height, 2.5);
  }
  const auto manifest = nlohmann::json::parse(library.manifestJson());
  EXPECT_EQ(manifest[0]["package"], "opencity-data");
  EXPECT_EQ(manifest[0]["licence"], "GPL-2+");
  // Surface sampling stays on the mesh bounds and is reproducible.
  const PointCloud a = sampleSurface(library.meshes()[0].mesh, 500, 3),
                   b = sampleSurface(library.meshes()[0].mesh, 500, 3);
  EXPECT_EQ(a, b);
  const PointCloud complete = completeCanonical(library.meshes()[0], 2048, 1);
  const AxisAlignedBox cb = boundingBox(complete);
  EXPECT_NEAR(cb.extent().x(), 1.0, 0.02);
  EXPECT_THROW(loadMesh("/nonexistent.ac"), MeshError);
}

/// An MD2 file of `mesh` (one frame, no OpenGL commands: the frames end the file, as in UFO:AI).
std::string md2Bytes(const TriangleMesh& mesh, float scale, const Eigen::Vector3f& translate) {
  const std::int32_t vertices = static_cast<std::int32_t>(mesh.vertices.size()),
                     triangles = static_cast<std::int32_t>(mesh.triangles.size());
  const std::int32_t frame_size = 40 + 4 * vertices, triangles_at = 68,
                     frames_at = triangles_at + 12 * triangles, end = frames_at + frame_size;
  const std::int32_t header[16] = {8, 64, 64, frame_size,   0,         vertices, 0,  triangles, 0,
                                   1, 68, 68, triangles_at, frames_at, 0,        end};
  std::string out = "IDP2";
  auto put = [&out](const void* data, std::size_t n) {
    out.append(static_cast<const char*>(data), n);
  };
  put(header, sizeof(header));
  for (const auto& t : mesh.triangles) {
    const std::uint16_t index[6] = {static_cast<std::uint16_t>(t[0]),
                                    static_cast<std::uint16_t>(t[1]),
                                    static_cast<std::uint16_t>(t[2]),
                                    0,
                                    0,
                                    0};
    put(index, sizeof(index));
  }
  const float frame[6] = {scale, scale, scale, translate.x(), translate.y(), translate.z()};
  put(frame, sizeof(frame));
  out.append(16, '\0');  // the frame's name
  for (const auto& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k)
      out.push_back(static_cast<char>(std::lround((v[k] - translate[k]) / scale)));
    out.push_back(0);  // normal index
  }
  return out;
}

/// `bytes` written to dir/name; its path.
std::string writeFile(const fs::path& dir, const std::string& name, const std::string& bytes) {
  std::ofstream(dir / name, std::ios::binary) << bytes;
  return (dir / name).string();
}

/// What loadMesh says of `path` ("no error" when it loads).
std::string meshError(const std::string& path) {
  try {
    loadMesh(path);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MeshLibraryTest, Md2FilesLoadTheirFirstFrameAndBadOnesNameTheFile) {
  const fs::path dir = fs::temp_directory_path() / "lc_md2";
  fs::create_directories(dir);
  const TriangleMesh box = boxMesh({-40, -20, 0}, {40, 20, 30});
  const std::string good = md2Bytes(box, 0.5f, {-40, -20, 0});
  auto write = [&](const std::string& name, const std::string& bytes) {
    return writeFile(dir, name, bytes);
  };
  const TriangleMesh loaded = loadMesh(write("box.MD2", good));
  ASSERT_EQ(loaded.triangles, box.triangles);
  ASSERT_EQ(loaded.vertices.size(), box.vertices.size());
  for (std::size_t i = 0; i < box.vertices.size(); ++i)
    EXPECT_LT((loaded.vertices[i] - box.vertices[i]).norm(), 1e-5) << i;
  auto error = [&](const std::string& name, const std::string& bytes) {
    return meshError(write(name, bytes));
  };
  EXPECT_NE(error("cut.md2", good.substr(0, good.size() - 3)).find("cut.md2: bad MD2 file"),
            std::string::npos);
  EXPECT_NE(error("head.md2", good.substr(0, 40)).find("head.md2: bad MD2 file"),
            std::string::npos);
  std::string bad_index = good;
  bad_index[68] = static_cast<char>(200);  // the first triangle's first vertex
  EXPECT_NE(error("index.md2", bad_index).find("names a vertex past 8"), std::string::npos);
  fs::remove_all(dir);
}

/// A Trigger Rally vehicle file naming `body` and `wheel` (paths beside it), with `wheels`
/// (each "x, y, z") of radius `radius` inside a part of scale `scale`.
std::string vehicleXml(const std::string& scale, const std::vector<std::string>& wheels,
                       const std::string& radius = "0.3") {
  std::string xml =
      "<?xml version=\"1.0\" ?>\n<vehicle name=\"t\" type=\"car\">\n"
      "<!-- <part model=\"commented.obj\" scale=\"1\"></part> -->\n"
      "<genparams mass=\"870.0\" wheelmodel=\"wheel.obj\" wheelscale=\"0.033\" />\n"
      "<part name=\"body\" pos=\"0.0, 0.2, 0.1\" model=\"body.obj\" scale=\"" +
      scale + "\">\n";
  for (const auto& w : wheels)
    xml += "  <wheel drive=\"1.0\" pos=\"" + w + "\" radius=\"" + radius + "\" />\n";
  return xml + "  <clip type=\"body\" pos=\"1.0, 1.5, 1.0\" />\n</part>\n</vehicle>\n";
}

TEST(MeshLibraryTest, TriggerRallyVehiclesPlaceTheirWheelsAndBadOnesNameTheFile) {
  const fs::path dir = fs::temp_directory_path() / "lc_trigger_vehicle";
  fs::create_directories(dir);
  // A body of 160 x 360 x 100 units at scale 0.01, and a wheel model 30 wide with a radius of
  // 30 units (axle along x) that the file's radius 0.3 makes 0.3 m.
  writeObj(boxMesh({-80, -200, -20}, {80, 160, 80}), dir / "body.obj");
  writeObj(boxMesh({-15, -30, -30}, {15, 30, 30}), dir / "wheel.obj");
  auto write = [&](const std::string& name, const std::string& xml) {
    return writeFile(dir, name, xml);
  };
  const std::vector<std::string> four = {"0.63, 0.87, -0.17", "-0.63, 0.87, -0.17",
                                         "0.63, -1.27, -0.17", "-0.63, -1.27, -0.17"};
  const TriangleMesh car = loadMesh(write("car.vehicle", vehicleXml("0.01", four)));
  EXPECT_EQ(car.triangles.size(), 12u * 5);  // the body and four wheels, not the commented part
  const AxisAlignedBox bounds = car.bounds();
  EXPECT_NEAR(bounds.min.x(), -0.8, 1e-5);         // the body's side
  EXPECT_NEAR(bounds.max.y(), 1.6, 1e-5);          // the body's front
  EXPECT_NEAR(bounds.min.y(), -2.0, 1e-5);         // the body's back
  EXPECT_NEAR(bounds.min.z(), -0.17 - 0.3, 1e-5);  // the wheels' bottom: centre - radius
  EXPECT_NEAR(bounds.max.z(), 0.8, 1e-5);          // the body's top
  // Each wheel is the model at 0.01 (0.3 m of radius over its 30 units): the area adds up.
  const double body_area = boxMesh({-80, -200, -20}, {80, 160, 80}).area();
  const double wheel_area = boxMesh({-15, -30, -30}, {15, 30, 30}).area();
  EXPECT_NEAR(car.area(), 1e-4 * (body_area + 4 * wheel_area), 1e-6);
  auto error = [&](const std::string& name, const std::string& xml) {
    return meshError(write(name, xml));
  };
  EXPECT_NE(error("scale.vehicle", vehicleXml("big", four)).find("scale.vehicle: bad Trigger"),
            std::string::npos);
  EXPECT_NE(error("pos.vehicle", vehicleXml("0.01", {"0.6, 0.8"})).find("three numbers"),
            std::string::npos);
  EXPECT_NE(error("radius.vehicle", vehicleXml("0.01", four, "-1")).find("radius > 0"),
            std::string::npos);
  EXPECT_NE(
      error("nowheel.vehicle", "<vehicle><part model=\"body.obj\" scale=\"1\"></part></vehicle>")
          .find("no <genparams wheelmodel>"),
      std::string::npos);
  const std::string good = vehicleXml("0.01", four);
  EXPECT_NE(error("cut.vehicle", good.substr(0, good.size() / 2)).find("not XML"),
            std::string::npos);
  fs::remove(dir / "wheel.obj");
  EXPECT_NE(error("missing.vehicle", vehicleXml("0.01", four)).find("wheel.obj: no such mesh"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(Scene, PointsPerCarFallWithDistanceLikeKitti) {
  const MeshLibrary library = opencity();
  const auto lasers =
      loadLaserCalibration(kSource + "/config/sensors/hdl64e_s2.1_calibration.json");
  const LidarSimulator sim(lasers, LidarConfig{});
  std::vector<std::size_t> counts;
  for (double distance : {6.0, 15.0, 30.0}) {
    StreetScene scene;
    scene.addCar(library.meshes()[0], distance, 0, 0.3, 0);
    const Sweep sweep = sim.sweep(scene.rays(), 5);
    const auto observations = observe(sweep, scene.objects());
    counts.push_back(observations[0].partial_sensor.size());
    EXPECT_GT(observations[0].hits_on_object, 0.8 * observations[0].partial_sensor.size());
    // The complete cloud in the sensor frame covers the object's box, and the partial lies on it.
    const PointCloud complete = completeInSensorFrame(scene.objects()[0], 4096, 1);
    for (const auto& p : complete)
      ASSERT_TRUE(scene.objects()[0].box.contains(p, 1e-6));
    if (!observations[0].partial_sensor.empty()) {
      EXPECT_LT(fidelity(observations[0].partial_sensor, complete), 0.05);
    }
  }
  // KITTI: thousands of points close by, tens to hundreds at 30 m.
  EXPECT_GT(counts[0], 1500u);
  EXPECT_GT(counts[0], counts[1]);
  EXPECT_GT(counts[1], counts[2]);
  EXPECT_GT(counts[2], 20u);
  EXPECT_LT(counts[2], 600u);
}

TEST(BoxCrop, GroundClearanceDropsTheRoadAndKeepsTheCarOnASimulatedSweep) {
  const MeshLibrary library = opencity();
  const auto lasers =
      loadLaserCalibration(kSource + "/config/sensors/hdl64e_s2.1_calibration.json");
  const LidarSimulator sim(lasers, LidarConfig{});
  StreetScene scene;
  scene.addCar(library.meshes()[0], 7, -3, 0.3, 0);
  scene.addCar(library.meshes()[1], 16, 4, -0.5, 1);
  const Sweep sweep = sim.sweep(scene.rays(), 5);
  std::vector<OrientedBox> boxes;
  for (const auto& o : scene.objects())
    boxes.push_back(o.box);
  const auto pcn = segmentByBoxes(sweep.points, boxes);
  const auto clear = segmentByBoxes(sweep.points, boxes, BoxCrop{0.0, 0.05});
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    const std::int32_t car = scene.objects()[b].label;
    auto count = [&](const Segment& s, bool on_car) {
      return std::count_if(s.indices.begin(), s.indices.end(), [&](std::int64_t i) {
        return (sweep.label[static_cast<std::size_t>(i)] == car) == on_car;
      });
    };
    // PCN's crop takes the road inside the box; 5 cm of clearance takes none of it and keeps
    // nearly all of the car (only the lowest few centimetres of the tyres).
    EXPECT_GT(count(pcn[b], false), 10) << "box " << b;
    EXPECT_EQ(count(clear[b], false), 0) << "box " << b;
    EXPECT_GE(count(clear[b], true), 0.97 * count(pcn[b], true)) << "box " << b;
    std::printf("box %zu: PCN crop %zu points (%ld road), clearance 0.05 m: %zu (car kept %.3f)\n",
                b, pcn[b].indices.size(), count(pcn[b], false), clear[b].indices.size(),
                static_cast<double>(count(clear[b], true)) / count(pcn[b], true));
  }
}

// ---- the visible surface ------------------------------------------------------------------

/// A closed 4 x 2 x 1.5 m box with a 1 m cube inside it (a car's shell and its seat).
TriangleMesh shellWithInterior() {
  TriangleMesh mesh = boxMesh({-2, -1, 0}, {2, 1, 1.5});
  mesh.append(boxMesh({-0.5, -0.5, 0.25}, {0.5, 0.5, 1.25}));
  return mesh;
}

TEST(VisibleSurface, DropsWhatIsInsideTheShell) {
  const TriangleMesh mesh = shellWithInterior();
  // Areas: the shell 2 (8 + 6 + 3) = 34 m^2, of it the floor 8; the cube 6. The default
  // directions (down to 10 degrees below the horizon) graze the floor from outside.
  EXPECT_NEAR(hiddenSurfaceShare(mesh, 20000, 1), 6.0 / 40.0, 0.015);
  VisibleSurfaceConfig from_above;
  from_above.min_elevation_deg = 0;  // no direction from below: the floor is hidden too
  EXPECT_NEAR(hiddenSurfaceShare(mesh, 20000, 1, from_above), 14.0 / 40.0, 0.015);
  const PointCloud visible = sampleVisibleSurface(mesh, 3000, 7);
  ASSERT_EQ(visible.size(), 3000u);
  std::size_t top = 0;
  for (const Eigen::Vector3d& p : visible) {
    EXPECT_FALSE(p.x() > -0.51 && p.x() < 0.51 && p.y() > -0.51 && p.y() < 0.51 && p.z() > 0.24 &&
                 p.z() < 1.26)
        << "a point of the interior cube: " << p.transpose();
    top += p.z() > 1.5 - 1e-6;
  }
  // Uniform over the shell's 34 m^2: the top is 8 of them.
  EXPECT_NEAR(static_cast<double>(top) / 3000.0, 8.0 / 34.0, 0.03);
  EXPECT_EQ(sampleVisibleSurface(mesh, 500, 7), sampleVisibleSurface(mesh, 500, 7));
  EXPECT_NE(sampleVisibleSurface(mesh, 500, 7), sampleVisibleSurface(mesh, 500, 8));
}

TEST(VisibleSurface, BadSettingsNameTheKeyAndValue) {
  VisibleSurfaceConfig c;
  c.directions = 4;
  EXPECT_EQ(test::validationError(c), "visible_surface directions must be in [8, 100000], got 4");
  c = {};
  c.min_elevation_deg = 85;
  EXPECT_NE(test::validationError(c).find("min_elevation_deg"), std::string::npos);
  c = {};
  c.tolerance = 0;
  EXPECT_NE(test::validationError(c).find("tolerance"), std::string::npos);
  EXPECT_EQ(parseCompleteSurface("visible", "k"), CompleteSurface::kVisible);
  EXPECT_EQ(parseCompleteSurface("mesh", "k"), CompleteSurface::kMesh);
  try {
    parseCompleteSurface("hull", "complete_surface");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "complete_surface must be mesh or visible, got 'hull'");
  }
}

TEST(Dataset, DeterministicResumableAndReadable) {
  const MeshLibrary library = opencity();
  const auto lasers =
      loadLaserCalibration(kSource + "/config/sensors/hdl64e_s2.1_calibration.json");
  const fs::path a = fs::temp_directory_path() / ("lc_ds_a_" + std::to_string(::getpid()));
  const fs::path b = fs::temp_directory_path() / ("lc_ds_b_" + std::to_string(::getpid()));
  fs::remove_all(a);
  fs::remove_all(b);
  DatasetConfig config;
  config.out_dir = a.string();
  config.views_per_mesh = 3;
  config.complete_points = 1024;
  config.num_threads = 2;
  const DatasetSummary first = buildDataset(library, lasers, config);
  EXPECT_EQ(first.written + first.failed, 12u);
  EXPECT_GE(first.written, 10u);
  for (const auto& e : fs::directory_iterator(a))  // complete clouds are written aside, renamed
    EXPECT_NE(e.path().filename().string().rfind(".part_", 0), 0u) << e.path();
  // Run again: everything is resumed, nothing rewritten.
  const DatasetSummary again = buildDataset(library, lasers, config);
  EXPECT_EQ(again.written, 0u);
  EXPECT_EQ(again.resumed, first.written);
  // Same seed elsewhere, one thread: identical files.
  config.out_dir = b.string();
  config.num_threads = 1;
  buildDataset(library, lasers, config);
  const DatasetReader ra = DatasetReader::open(a.string(), "train"),
                      rb = DatasetReader::open(b.string(), "train");
  ASSERT_EQ(ra.samples().size(), rb.samples().size());
  ASSERT_GT(ra.samples().size(), 0u);
  for (std::size_t i = 0; i < ra.samples().size(); ++i) {
    EXPECT_EQ(ra.partial(i), rb.partial(i));
    EXPECT_EQ(ra.samples()[i].split, "train");
    const PointCloud complete = ra.complete(i);
    EXPECT_EQ(complete.size(), 1024u);
    EXPECT_EQ(ra.partial(i).size(), ra.samples()[i].points);
    // The view's box is the mesh's own: its proportions are the complete cloud's extents.
    const BoxProportions box = ra.boxProportions(i);
    const AxisAlignedBox extent = boundingBox(complete);
    EXPECT_NEAR(box.width, extent.extent().z(), 0.02) << ra.samples()[i].box_path;
    EXPECT_NEAR(box.height, extent.extent().y(), 0.02) << ra.samples()[i].box_path;
  }
  // The visible surface beside each complete cloud: as many points, another cloud, reproducible.
  const DatasetReader va = DatasetReader::open(a.string(), "train", CompleteSurface::kVisible),
                      vb = DatasetReader::open(b.string(), "train", CompleteSurface::kVisible);
  ASSERT_EQ(va.samples().size(), ra.samples().size());
  EXPECT_NE(va.samples()[0].complete_path, ra.samples()[0].complete_path);
  EXPECT_NE(va.samples()[0].complete_path.find("/train/visible_complete/"), std::string::npos);
  EXPECT_EQ(va.complete(0).size(), 1024u);
  EXPECT_EQ(va.complete(0), vb.complete(0));
  EXPECT_NE(va.complete(0), ra.complete(0));
  // A folder made before the visible surface: the reader says what to run, and a rerun adds it.
  fs::remove(va.samples()[0].complete_path);
  try {
    va.complete(0);
    ADD_FAILURE() << "no error for a missing visible-surface cloud";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run `lidar_completion dataset` again"), std::string::npos)
        << e.what();
  }
  config.out_dir = a.string();
  EXPECT_EQ(buildDataset(library, lasers, config).written, 0u) << "no view is cast again";
  EXPECT_EQ(va.complete(0), vb.complete(0));
  // Other settings in the same folder are refused.
  config.seed = 99;
  EXPECT_THROW(buildDataset(library, lasers, config), std::runtime_error);
  EXPECT_THROW(DatasetReader::open("/nonexistent_dataset", "train"), std::runtime_error);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(ShapeAugmentation, VariantsAreDeterministicInRangeAndKeepTheSourceUnchanged) {
  const MeshLibrary library = opencity();
  const LibraryMesh& source = library.meshes().front();
  ShapeAugmentationConfig config;
  config.variants_per_mesh = 20;
  const TriangleMesh before = source.mesh;
  for (std::size_t v = 1; v <= config.variants_per_mesh; ++v) {
    const LibraryMesh a = makeVariant(source, config, v, 1), b = makeVariant(source, config, v, 1);
    EXPECT_EQ(a.mesh.vertices, b.mesh.vertices) << "deterministic for a seed";
    EXPECT_EQ(a.entry.split, source.entry.split);
    EXPECT_EQ(sourceMeshId(a.entry.id), source.entry.id);
    const Eigen::Vector3d e = a.mesh.bounds().extent(), src = source.mesh.bounds().extent();
    auto inRange = [](double value, double source_value, double lo, double hi) {
      return value >= std::min(lo, source_value) - 1e-4 &&
             value <= std::max(hi, source_value) + 1e-4;
    };
    EXPECT_TRUE(inRange(e.x(), src.x(), config.min_length, config.max_length)) << e.transpose();
    EXPECT_TRUE(inRange(e.y(), src.y(), config.min_width, config.max_width)) << e.transpose();
    EXPECT_TRUE(inRange(e.z(), src.z(), config.min_height, config.max_height)) << e.transpose();
    EXPECT_NEAR(a.box.length, e.x(), 1e-9);
    EXPECT_LT(a.mesh.bounds().center().norm(), 1e-3) << "re-centred on its box";
    EXPECT_NE(a.geometry_hash, source.geometry_hash);
  }
  EXPECT_NE(makeVariant(source, config, 1, 1).mesh.vertices,
            makeVariant(source, config, 1, 2).mesh.vertices);
  EXPECT_EQ(source.mesh.vertices, before.vertices);
  EXPECT_THROW(makeVariant(source, config, 0, 1), std::invalid_argument);
  EXPECT_EQ(sourceMeshId("car_1~a07"), "car_1");
  EXPECT_EQ(sourceMeshId("car_1"), "car_1");
}

TEST(ShapeAugmentation, TheWarpsAreMonotoneAndTheExtentsExact) {
  // A unit-density box of sample vertices: every member of the family keeps their order along
  // each axis (no surface folds over) and lands on the drawn extents.
  TriangleMesh box = boxMesh({-2, -0.9, -0.7}, {2, 0.9, 0.7});
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(-1, 1);
  for (int i = 0; i < 400; ++i)
    box.vertices.push_back({2 * unit(rng), 0.9f * unit(rng), 0.7f * unit(rng)});
  ShapeAugmentationConfig config;
  config.max_overhang = 0.25;
  config.max_cabin_shift = 0.15;
  config.max_roof_change = 0.15;
  for (const double sign : {-1.0, 1.0}) {
    ShapeDeformation d;
    d.overhang = sign * config.max_overhang;
    d.cabin_shift = sign * config.max_cabin_shift;
    d.roof = sign * config.max_roof_change;
    d.taper = sign * config.max_taper;
    d.length = 4.2, d.width = 1.8, d.height = 1.5;
    const TriangleMesh out = deformMesh(box, d);
    const Eigen::Vector3d e = out.bounds().extent();
    EXPECT_NEAR(e.x(), 4.2, 1e-5);
    EXPECT_NEAR(e.y(), 1.8, 1e-5);
    EXPECT_NEAR(e.z(), 1.5, 1e-5);
    for (std::size_t i = 8; i + 1 < box.vertices.size(); ++i) {
      const auto &p = box.vertices[i], &q = box.vertices[i + 1];
      const auto &pp = out.vertices[i], &qq = out.vertices[i + 1];
      EXPECT_EQ(p.x() < q.x(), pp.x() < qq.x()) << "length warp must stay monotone";
    }
  }
}

TEST(ShapeAugmentation, BadRangesNameTheKeyAndValue) {
  auto message = [](const ShapeAugmentationConfig& c) { return test::validationError(c); };
  ShapeAugmentationConfig c;
  c.max_overhang = 0.4;
  EXPECT_NE(message(c).find("max_overhang"), std::string::npos) << message(c);
  c = {};
  c.min_length = 6, c.max_length = 5;
  EXPECT_NE(message(c).find("min_length"), std::string::npos) << message(c);
  c = {};
  c.max_taper = std::nan("");
  EXPECT_NE(message(c).find("max_taper"), std::string::npos) << message(c);
  c = {};
  c.max_height = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(c).find("max_height"), std::string::npos) << message(c);
  EXPECT_EQ(message(ShapeAugmentationConfig{}), "");
}

TEST(ShapeAugmentation, SplicedHalvesMeetAtTheCutAndLoseNoSurface) {
  // Two boxes of different size: the rear one is fitted to the front's box, so the splice of
  // two boxes is the front's box again, with exactly its area (clipping adds and loses none).
  const TriangleMesh front = boxMesh({-2, -0.9, -0.7}, {2, 0.9, 0.7});
  const TriangleMesh rear = boxMesh({-1, -0.5, 0}, {1.5, 0.5, 1.2});
  for (const double cut_u : {-0.3, 0.0, 0.15}) {
    const TriangleMesh out = spliceMeshes(front, rear, cut_u);
    const AxisAlignedBox b = out.bounds(), f = front.bounds();
    EXPECT_LT((b.min - f.min).norm(), 1e-5);
    EXPECT_LT((b.max - f.max).norm(), 1e-5);
    EXPECT_NEAR(out.area(), front.area(), 1e-4);
    // Every triangle lies on one side of the cut plane.
    const double cut = 2 * cut_u;
    for (const auto& t : out.triangles) {
      double lo = 1e9, hi = -1e9;
      for (auto i : t)
        lo = std::min<double>(lo, out.vertices[i].x()),
        hi = std::max<double>(hi, out.vertices[i].x());
      EXPECT_TRUE(lo >= cut - 1e-5 || hi <= cut + 1e-5) << lo << " " << hi;
    }
  }
  // A front with a fin at its rear end: behind the cut the fin is gone and the rear box takes
  // its place, fitted to the finned box (z up to 1.0) and scaled down to the front's section
  // at the cut (z up to 0.7) there, so that the roof line meets the front's at the seam.
  TriangleMesh finned = front;
  finned.append(boxMesh({-1.9, -0.1, 0.7}, {-1.5, 0.1, 1.0}));
  const TriangleMesh spliced = spliceMeshes(finned, rear, 0.0);
  auto topNear = [&](double x) {
    double top = -1e9;
    for (const auto& t : spliced.triangles)
      for (auto i : t)
        if (std::abs(spliced.vertices[i].x() - x) < 1e-4)
          top = std::max<double>(top, spliced.vertices[i].z());
    return top;
  };
  EXPECT_NEAR(topNear(0.0), 0.7, 1e-4) << "the seam";
  EXPECT_NEAR(topNear(-2.0), 1.0, 1e-4) << "the rear end keeps the fitted height";
  EXPECT_NEAR(spliced.bounds().min.z(), -0.7, 1e-5) << "the floor stays";
  EXPECT_THROW(spliceMeshes(front, rear, 1.0), InvalidInput);
  EXPECT_THROW(spliceMeshes(front, boxMesh({0, 0, 0}, {1, 1, 0}), 0.0), InvalidInput);
}

TEST(ShapeAugmentation, SplicedVariantsNameTheirPartnerAndAreDeterministic) {
  const MeshLibrary library = opencity();
  const std::vector<const LibraryMesh*> train = library.split("train");
  ASSERT_GE(train.size(), 2u);
  const LibraryMesh& source = *train.front();
  ShapeAugmentationConfig config;
  // Off: partners change nothing (variants made before splicing existed stay the same).
  for (std::size_t v = 1; v <= 3; ++v)
    EXPECT_EQ(makeVariant(source, config, v, 1, train).mesh.vertices,
              makeVariant(source, config, v, 1).mesh.vertices);
  EXPECT_TRUE(makeVariant(source, config, 1, 1, train).splice_partner.empty());
  config.splice_probability = 1;
  std::set<std::string> partners;
  for (std::size_t v = 1; v <= 8; ++v) {
    const LibraryMesh a = makeVariant(source, config, v, 1, train);
    EXPECT_EQ(a.mesh.vertices, makeVariant(source, config, v, 1, train).mesh.vertices);
    EXPECT_NE(a.splice_partner, source.entry.id);
    EXPECT_EQ(library.split("train").size(), train.size());
    bool known = false;
    for (const LibraryMesh* m : train)
      known = known || m->entry.id == a.splice_partner;
    EXPECT_TRUE(known) << a.splice_partner << " is not a training mesh";
    partners.insert(a.splice_partner);
    EXPECT_EQ(sourceMeshId(a.entry.id), source.entry.id);
    EXPECT_NEAR(a.box.length, a.mesh.bounds().extent().x(), 1e-9);
    EXPECT_NE(a.geometry_hash, makeVariant(source, ShapeAugmentationConfig{}, v, 1).geometry_hash);
  }
  EXPECT_FALSE(partners.empty());
  // No partner but itself: not spliced.
  EXPECT_TRUE(makeVariant(source, config, 1, 1, {&source}).splice_partner.empty());
  config.splice_probability = 1.5;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config.splice_probability = 0.5;
  config.max_splice_offset = 0.6;
  try {
    config.validate();
    ADD_FAILURE() << "max_splice_offset 0.6 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_splice_offset"), std::string::npos) << e.what();
  }
}

// Two builds of one folder: the second waits for the first's lock, then finds its views done.
TEST(Dataset, ASecondBuildOfTheSameFolderWaitsForTheFirst) {
  const MeshLibrary library = opencity();
  const auto lasers =
      loadLaserCalibration(kSource + "/config/sensors/hdl64e_s2.1_calibration.json");
  const fs::path dir = test::tempDir("lc_ds_lock_");
  DatasetConfig config;
  config.out_dir = dir.string();
  config.views_per_mesh = 1;
  config.complete_points = 256;
  // Another process's build, as the kernel sees it: an exclusive flock on DIR/.lock.
  const int holder = ::open((dir / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(holder, 0);
  ASSERT_EQ(::flock(holder, LOCK_EX), 0);
  std::atomic<bool> finished{false};
  DatasetSummary summary;
  std::thread build([&] {
    summary = buildDataset(library, lasers, config);
    finished = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  EXPECT_FALSE(finished) << "built while the folder was locked";
  EXPECT_FALSE(fs::exists(dir / "index.json"));
  ::close(holder);  // the other build is done
  build.join();
  EXPECT_TRUE(finished);
  EXPECT_EQ(summary.written + summary.failed, 4u);
  EXPECT_EQ(buildDataset(library, lasers, config).written, 0u) << "the lock is released";
  fs::remove_all(dir);
}

// Augmented data set: variants only of training meshes, each with its own complete cloud and
// views; validation and test untouched; resumable; settings recorded.
TEST(Dataset, AugmentedSetKeepsSplitsBySourceMeshAndResumes) {
  const MeshLibrary library = opencity();
  const auto lasers =
      loadLaserCalibration(kSource + "/config/sensors/hdl64e_s2.1_calibration.json");
  const fs::path dir = fs::temp_directory_path() / ("lc_ds_aug_" + std::to_string(::getpid()));
  const fs::path plain = fs::temp_directory_path() / ("lc_ds_plain_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::remove_all(plain);
  DatasetConfig config;
  config.out_dir = dir.string();
  config.views_per_mesh = 2;
  config.views_per_variant = 1;
  config.complete_points = 512;
  config.num_threads = 2;
  config.augmentation.variants_per_mesh = 3;
  const DatasetSummary first = buildDataset(library, lasers, config);
  const std::size_t train_meshes = library.split("train").size();
  EXPECT_EQ(first.written + first.failed, 4 * 2 + train_meshes * 3 * 1);
  const DatasetReader train = DatasetReader::open(dir.string(), "train");
  std::set<std::string> variants;
  for (const auto& s : train.samples()) {
    if (s.mesh_id != s.source_mesh)
      variants.insert(s.mesh_id);
    EXPECT_EQ(s.source_mesh, sourceMeshId(s.mesh_id));
  }
  EXPECT_GE(variants.size(), train_meshes * 3 - 1);
  // train/complete (the MMD bank) holds the unmodified meshes only.
  std::size_t bank_files = 0;
  for (const auto& e : fs::directory_iterator(dir / "train" / "complete")) {
    EXPECT_EQ(e.path().stem().string().find('~'), std::string::npos) << e.path();
    ++bank_files;
  }
  EXPECT_EQ(bank_files, train_meshes);
  for (const char* split : {"val", "test"}) {
    const DatasetReader reader = DatasetReader::open(dir.string(), split);
    for (const auto& s : reader.samples()) {
      EXPECT_EQ(s.mesh_id, s.source_mesh) << "no variant of a " << split << " mesh";
    }
  }
  // The originals' views are the ones a plain set with the same seed has.
  DatasetConfig plain_config = config;
  plain_config.out_dir = plain.string();
  plain_config.augmentation.variants_per_mesh = 0;
  buildDataset(library, lasers, plain_config);
  const DatasetReader p = DatasetReader::open(plain.string(), "test"),
                      q = DatasetReader::open(dir.string(), "test");
  ASSERT_EQ(p.samples().size(), q.samples().size());
  for (std::size_t i = 0; i < p.samples().size(); ++i)
    EXPECT_EQ(p.partial(i), q.partial(i));
  // Interrupted: remove one variant view and its log line survives only as a missing file.
  const DatasetSummary again = buildDataset(library, lasers, config);
  EXPECT_EQ(again.written, 0u);
  EXPECT_EQ(again.resumed, first.written);
  fs::remove(train.samples().back().partial_path);
  EXPECT_EQ(buildDataset(library, lasers, config).written, 1u);
  // The view made again is logged twice; the index lists it once.
  const DatasetSummary third = buildDataset(library, lasers, config);
  EXPECT_EQ(third.written, 0u);
  EXPECT_EQ(third.resumed, first.written);
  EXPECT_EQ(DatasetReader::open(dir.string(), "train").samples().size(), train.samples().size());
  // Other augmentation settings in the same folder are refused.
  config.augmentation.max_taper = 0.05;
  EXPECT_THROW(buildDataset(library, lasers, config), std::runtime_error);
  config.augmentation.max_taper = ShapeAugmentationConfig{}.max_taper;
  config.augmentation.splice_probability = 0.5;
  EXPECT_THROW(buildDataset(library, lasers, config), std::runtime_error) << "splicing differs";
  // Spliced: each variant's partner is another training mesh, named in the index.
  fs::remove_all(dir);
  config.augmentation.splice_probability = 1;
  buildDataset(library, lasers, config);
  std::set<std::string> train_ids;
  for (const LibraryMesh* m : library.split("train"))
    train_ids.insert(m->entry.id);
  const nlohmann::json index = nlohmann::json::parse(std::ifstream(dir / "index.json"));
  ASSERT_EQ(index.at("variants").size(), train_meshes * 3);
  for (const auto& v : index.at("variants")) {
    const std::string partner = v.value("splice_partner", "");
    EXPECT_TRUE(train_ids.count(partner)) << v.dump();
    EXPECT_NE(partner, v.at("source_mesh").get<std::string>());
  }
  EXPECT_EQ(index.at("settings").at("augmentation").at("splice_probability"), 1.0);
  fs::remove_all(dir);
  fs::remove_all(plain);
}

TEST(DriftingOdometry, ScalesEachStepAndDriftsItsHeading) {
  auto pose = [](double x, double y, double yaw_deg) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = Eigen::Vector3d(x, y, 1.73);
    p.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).matrix();
    return p;
  };
  // Exact: every pose as given, turns included.
  DriftingOdometry exact({});
  for (int k = 0; k < 5; ++k) {
    const Eigen::Isometry3d p = pose(3.0 * k, 0.5 * k, 10.0 * k);
    EXPECT_TRUE(exact.update(p, 0.1 * k).isApprox(p, 1e-12)) << k;
  }
  // Straight along +x at 8 m/s with 2% scale error and 1 degree/s of drift: the first pose is
  // exact, the steps 2% longer and turned by the heading error so far.
  OdometryErrorConfig config;
  config.scale_error = 0.02;
  config.yaw_drift_deg_s = 1.0;
  DriftingOdometry odometry(config);
  EXPECT_TRUE(odometry.update(pose(5, 0, 0), 0).isApprox(pose(5, 0, 0), 1e-12));
  Eigen::Vector3d expected(5, 0, 1.73);
  double heading = 0;
  Eigen::Isometry3d last;
  for (int k = 1; k <= 10; ++k) {
    expected += 0.8 * 1.02 * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0);
    heading += 0.1 * M_PI / 180;
    last = odometry.update(pose(5 + 0.8 * k, 0, 0), 0.1 * k);
    EXPECT_LT((last.translation() - expected).norm(), 1e-9) << k;
  }
  EXPECT_NEAR(Eigen::AngleAxisd(last.linear()).angle(), 1.0 * M_PI / 180, 1e-9);
  EXPECT_NEAR(last.translation().x(), 5 + 8.16, 1e-3);  // 8 m reported as 8.16
  // A stamp going back (a bag looped) starts it exactly again.
  EXPECT_TRUE(odometry.update(pose(1, 2, 3), 0.05).isApprox(pose(1, 2, 3), 1e-12));
  for (auto [scale, yaw] : {std::pair{0.5, 0.0}, {-0.6, 0.0}, {0.0, 11.0}, {std::nan(""), 0.0}}) {
    OdometryErrorConfig bad;
    bad.scale_error = scale;
    bad.yaw_drift_deg_s = yaw;
    EXPECT_THROW(DriftingOdometry{bad}, std::invalid_argument) << scale << " " << yaw;
  }
}

TEST(DriftingOdometry, JitterIsIndependentPerPoseAndNotIntegrated) {
  OdometryErrorConfig config;
  config.position_jitter_m = 0.02;
  config.yaw_jitter_deg = 0.1;
  config.jitter_seed = 7;
  DriftingOdometry a(config), b(config);
  double sum_x = 0, sum_xx = 0, sum_yaw2 = 0, max_x = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.translation() = Eigen::Vector3d(0.8 * k, 0, 1.73);
    const Eigen::Isometry3d p = a.update(truth, 0.1 * k);
    EXPECT_TRUE(p.isApprox(b.update(truth, 0.1 * k), 0)) << "deterministic for the seed";
    const double dx = p.translation().x() - truth.translation().x();
    EXPECT_EQ(p.translation().z(), 1.73);
    sum_x += dx;
    sum_xx += dx * dx;
    max_x = std::max(max_x, std::abs(dx));
    const double yaw = std::atan2(p.linear()(1, 0), p.linear()(0, 0));
    sum_yaw2 += yaw * yaw;
  }
  // Mean near 0, spread the sigma's, and never a random walk's (which would reach ~1.3 m here).
  EXPECT_NEAR(sum_x / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum_xx / n), 0.02, 0.002);
  EXPECT_LT(max_x, 0.1);
  EXPECT_NEAR(std::sqrt(sum_yaw2 / n) * 180 / M_PI, 0.1, 0.01);
  for (auto [position, yaw] : {std::pair{-0.01, 0.0}, {6.0, 0.0}, {0.0, 11.0}, {0.0, -1.0}}) {
    OdometryErrorConfig bad;
    bad.position_jitter_m = position;
    bad.yaw_jitter_deg = yaw;
    EXPECT_THROW(DriftingOdometry{bad}, std::invalid_argument) << position << " " << yaw;
  }
  EXPECT_FALSE(config.exact());
}

}  // namespace
}  // namespace lidar_completion

// KITTI readers and writers on small drives written in the real formats (velodyne .bin,
// timestamps, tracklet XML as the devkit writes it, calibration text), kitti2bag and kitti-cars.
#include <gtest/gtest.h>
#include <lidar_completion/SegmentedObjectArray.h>
#include <lidar_completion/TrackedObjectArray.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "lidar_completion/core/io.h"
#include "lidar_completion/ros/drive_bag.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

void expectKittiError(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no error, expected '" << fragment << "'";
  } catch (const KittiFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

/// A small drive in KITTI's raw layout, made from a simulated drive of the opencity cars.
struct SyntheticDrive {
  fs::path root, drive;
  std::size_t frames = 4;
  SyntheticDrive() {
    root = fs::temp_directory_path() / ("lc_kitti_" + std::to_string(::getpid())) / "2011_09_26";
    drive = root / "2011_09_26_drive_0009_sync";
    fs::remove_all(root);
    fs::create_directories(drive / "velodyne_points" / "data");
    MeshLibraryConfig config;
    config.catalogue = std::string(LC_SOURCE_DIR) + "/config/meshes.yaml";
    config.sources = {"opencity"};
    static const MeshLibrary library = MeshLibrary::load(config);
    std::vector<const LibraryMesh*> meshes;
    for (const auto& m : library.meshes())
      meshes.push_back(&m);
    DriveConfig dc;
    dc.frames = frames;
    dc.lidar.azimuth_steps = 800;
    dc.lidar.num_threads = 2;
    const DriveSimulator sim(meshes,
                             loadLaserCalibration(std::string(LC_SOURCE_DIR) +
                                                  "/config/sensors/hdl64e_s2.1_calibration.json"),
                             dc);
    drive = writeKittiRawDrive(sim, root.string(), drive.filename().string(), 30.0);
  }
  ~SyntheticDrive() { fs::remove_all(root.parent_path()); }
};

TEST(Kitti, ReadersOnAFileSetInTheRealFormats) {
  SyntheticDrive synthetic;
  const KittiDrive drive = KittiDrive::open(synthetic.drive.string());
  ASSERT_EQ(drive.velodyne_files.size(), 4u);
  ASSERT_EQ(drive.timestamps.size(), 4u);
  EXPECT_NEAR(drive.timestamps[1] - drive.timestamps[0], 0.1, 1e-6);
  EXPECT_NEAR(drive.timestamps[0], 1317021000.0,
              1e-3);  // 2011-09-26 07:10:00 UTC, the drive's first stamp
  EXPECT_TRUE(drive.has_imu_to_velo);
  EXPECT_NEAR(drive.imu_to_velo.translation.x(), -0.81, 1e-9);
  ASSERT_FALSE(drive.tracklets.empty());
  const KittiSweep sweep = readKittiVelodyne(drive.velodyne_files[0]);
  EXPECT_GT(sweep.points.size(), 10000u);
  EXPECT_EQ(sweep.points.size(), sweep.reflectance.size());
  // Tracklet boxes: the pose is the bottom-face centre; the box is upright above it.
  const Tracklet& t = drive.tracklets.front();
  const OrientedBox box = t.box(t.first_frame);
  EXPECT_NEAR(box.center.z() - t.h / 2, t.poses[0].tz, 1e-9);
  EXPECT_NEAR(box.corners()[0].z(), t.poses[0].tz, 1e-9);
  // OXTS: imu_link's poses in the world at the first packet are the ego car's 8 m/s along x
  // (east), level, to well under a millimetre after the round trip through latitude and longitude.
  ASSERT_EQ(drive.imu_poses.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector3d expected(0.8 * static_cast<double>(k), 0, 0);
    EXPECT_LT((drive.imu_poses[k].translation - expected).norm(), 1e-4) << k;
    EXPECT_TRUE(drive.imu_poses[k].rotation.isApprox(Eigen::Matrix3d::Identity(), 1e-9)) << k;
  }
  EXPECT_TRUE(KittiDrive::open(synthetic.drive.string(), false).imu_poses.empty());
}

TEST(Kitti, OxtsPosesFollowTheDevkitsProjection) {
  // 0.001 degrees east at 49 N is R cos(49) 0.001 pi / 180 metres; north, the Mercator northing.
  const OxtsProjection at{49.0, 8.4, 110.0};
  const double radius = 6378137.0, degree = M_PI / 180;
  const Eigen::Vector3d east = at.toLocal(49.0, 8.401, 112.5);
  EXPECT_NEAR(east.x(), radius * std::cos(49 * degree) * 0.001 * degree, 1e-6);
  EXPECT_NEAR(east.y(), 0, 1e-9);
  EXPECT_NEAR(east.z(), 2.5, 1e-12);
  const Eigen::Vector3d north = at.toLocal(49.001, 8.4, 110.0);
  EXPECT_NEAR(
      north.y(),
      radius * std::cos(49 * degree) *
          std::log(std::tan((90 + 49.001) * degree / 2) / std::tan((90 + 49.0) * degree / 2)),
      1e-6);
  EXPECT_NEAR(north.y(), 111.2e3 * 0.001, 0.5);  // about a kilometre's thousandth of a degree
  // Packets from poses and back, through the files: turned, tilted and kilometres away.
  const fs::path dir = test::tempDir("lc_kitti_oxts_");
  std::vector<RigidTransform> truth(3);
  truth[1].translation = {1200.5, -340.25, 3.75};
  truth[1].rotation = (Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
  truth[2].translation = {-20, 4000, -1};
  truth[2].rotation = Eigen::AngleAxisd(-3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<OxtsPacket> packets;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const std::string file = (dir / (std::to_string(k) + ".txt")).string();
    writeKittiOxts(file, oxtsPacket(at, truth[k]));
    packets.push_back(readKittiOxts(file));
  }
  const std::vector<RigidTransform> poses = oxtsPoses(packets);
  ASSERT_EQ(poses.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_LT((poses[k].translation - truth[k].translation).norm(), 1e-4) << k;
    EXPECT_TRUE(poses[k].rotation.isApprox(truth[k].rotation, 1e-9)) << k;
  }
  fs::remove_all(dir);
}

TEST(Kitti, TimestampsFormatAndReadBack) {
  const fs::path dir = test::tempDir("lc_kitti_stamps_");
  writeText(dir / "timestamps.txt", formatKittiTimestamp(1317021000.25) + "\n" +
                                        formatKittiTimestamp(1317021000.9999999999) + "\n");
  EXPECT_EQ(formatKittiTimestamp(1317021000.25), "2011-09-26 07:10:00.250000000");
  const std::vector<double> stamps = readKittiTimestamps((dir / "timestamps.txt").string());
  ASSERT_EQ(stamps.size(), 2u);
  EXPECT_NEAR(stamps[0], 1317021000.25, 1e-6);
  EXPECT_NEAR(stamps[1], 1317021001.0, 1e-6);  // rounded up into the next second
  fs::remove_all(dir);
}

TEST(Kitti, BadOxtsFilesNameTheFile) {
  const fs::path dir = test::tempDir("lc_kitti_badoxts_");
  writeText(dir / "short.txt", "49.0 8.4 110 0 0 0 1 2 3\n");
  expectKittiError([&] { readKittiOxts((dir / "short.txt").string()); },
                   "short.txt:1: an OXTS packet needs 30 numbers");
  writeText(dir / "word.txt", "49.0 8.4 abc\n");
  expectKittiError([&] { readKittiOxts((dir / "word.txt").string()); }, "word.txt:1: 'abc'");
  std::string packet = "95 8.4 110 0 0 0";
  for (int k = 0; k < 24; ++k)
    packet += " 0";
  writeText(dir / "lat.txt", packet + "\n");
  expectKittiError([&] { readKittiOxts((dir / "lat.txt").string()); }, "lat.txt:1: latitude");
  writeText(dir / "two.txt", "1 2 3\n4 5 6\n");
  expectKittiError([&] { readKittiOxts((dir / "two.txt").string()); }, "two.txt:2: one packet");
  expectKittiError([&] { readKittiOxts((dir / "none.txt").string()); }, "none.txt: cannot open");
  fs::remove_all(dir);
  // In a sync drive a missing packet leaves its sweep without a pose within 0.05 s.
  SyntheticDrive synthetic;
  const fs::path oxts = synthetic.drive / "oxts";
  fs::remove(oxts / "data" / "0000000003.txt");
  expectKittiError([&] { KittiDrive::open(synthetic.drive.string()); },
                   "sweep 3 has no OXTS packet within 0.05");
  // Packets at 20 Hz, 10 ms after every other sweep: each sweep takes the one nearest in time.
  fs::remove_all(oxts);
  fs::create_directories(oxts / "data");
  const double first_sweep = KittiDrive::open(synthetic.drive.string(), false).timestamps[0];
  const OxtsProjection at{49.0, 8.4, 110.0};
  {
    std::ofstream stamps(oxts / "timestamps.txt");
    for (int i = 0; i < 8; ++i) {
      RigidTransform pose;
      pose.translation.x() = i;
      char name[32];
      std::snprintf(name, sizeof name, "%010d.txt", i);
      writeKittiOxts((oxts / "data" / name).string(), oxtsPacket(at, pose));
      stamps << formatKittiTimestamp(first_sweep + 0.05 * i + 0.01) << '\n';
    }
  }
  const KittiDrive matched = KittiDrive::open(synthetic.drive.string());
  ASSERT_EQ(matched.imu_poses.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_NEAR(matched.imu_poses[k].translation.x(), 2.0 * static_cast<double>(k), 1e-4) << k;
  // A packet file missing: the others keep their times by their frame numbers.
  fs::remove(oxts / "data" / "0000000002.txt");
  const KittiDrive gap = KittiDrive::open(synthetic.drive.string());
  ASSERT_EQ(gap.imu_poses.size(), 4u);
  // Sweep 1: packet 1 is 0.04 s before it, packet 3 0.06 s after.
  EXPECT_NEAR(gap.imu_poses[1].translation.x(), 1.0, 1e-4);
  EXPECT_NEAR(gap.imu_poses[3].translation.x(), 6.0, 1e-4);
  writeText(oxts / "timestamps.txt", formatKittiTimestamp(first_sweep) + "\n");
  expectKittiError([&] { KittiDrive::open(synthetic.drive.string()); },
                   "timestamps.txt: no line for packet 1 (1 lines)");
  writeText(oxts / "data" / "notes.txt", "0\n");
  expectKittiError([&] { KittiDrive::open(synthetic.drive.string()); },
                   "notes.txt: not a frame-numbered packet");
  fs::remove(oxts / "data" / "notes.txt");
  fs::remove(oxts / "timestamps.txt");
  expectKittiError([&] { KittiDrive::open(synthetic.drive.string()); },
                   "7 OXTS packets for 4 sweeps and no oxts/timestamps.txt");
  writeText(oxts / "data" / "0000000002.txt", "garbage\n");
  expectKittiError([&] { KittiDrive::open(synthetic.drive.string()); }, "0000000002.txt:1:");
  EXPECT_TRUE(KittiDrive::open(synthetic.drive.string(), false).imu_poses.empty());
}

TEST(Kitti, BadFilesNameTheFileAndTheLine) {
  const fs::path dir = test::tempDir("lc_kitti_bad_");
  writeText(dir / "cut.bin", std::string(33, '\0'));
  expectKittiError([&] { readKittiVelodyne((dir / "cut.bin").string()); }, "not a multiple of 16");
  writeText(dir / "timestamps.txt", "2011-09-26 13:02:25.964389445\n2011/09/26 13:02:26\n");
  expectKittiError([&] { readKittiTimestamps((dir / "timestamps.txt").string()); },
                   "timestamps.txt:2:");
  writeText(dir / "calib.txt", "R: 1 0 0 0 1 0 0 0\nT: 0 0 0\n");
  expectKittiError([&] { readKittiRigidCalibration((dir / "calib.txt").string()); },
                   "calib.txt:1: R needs 9");
  writeText(dir / "calib2.txt", "R: 1 0 0 0 1 0 0 0 1\nT: 0 zero 0\n");
  expectKittiError([&] { readKittiRigidCalibration((dir / "calib2.txt").string()); },
                   "calib2.txt:2:");
  writeText(dir / "calib3.txt", "R: 2 0 0 0 1 0 0 0 1\nT: 0 0 0\n");
  expectKittiError([&] { readKittiRigidCalibration((dir / "calib3.txt").string()); },
                   "not a rotation");
  writeText(dir / "t1.xml",
            "<?xml version=\"1.0\"?>\n<boost_serialization>\n<tracklets>\n<count>1</count>\n"
            "<item>\n<objectType>Car</objectType>\n<h>1.5</h>\n<w>abc</w>\n");
  expectKittiError([&] { readKittiTracklets((dir / "t1.xml").string()); }, "t1.xml:");
  writeText(dir / "t2.xml",
            "<?xml version=\"1.0\"?>\n<boost_serialization>\n<tracklets>\n<count>1</count>\n"
            "<item>\n<objectType>Car</objectType>\n<h>1.5</h>\n<w>abc</w>\n<l>4</l>\n"
            "<first_frame>0</first_frame>\n<poses><count>0</count></poses>\n</item>\n"
            "</tracklets>\n</boost_serialization>\n");
  expectKittiError([&] { readKittiTracklets((dir / "t2.xml").string()); },
                   "t2.xml:8: <w> is not a number");
  writeText(dir / "t3.xml",
            "<?xml version=\"1.0\"?>\n<boost_serialization>\n<tracklets>\n<count>2</count>\n"
            "</tracklets>\n</boost_serialization>\n");
  expectKittiError([&] { readKittiTracklets((dir / "t3.xml").string()); },
                   "t3.xml:3: <count> says 2 items, found 0");
  writeText(dir / "box.txt", "0 0 0\n1 1 1\n");
  expectKittiError([&] { readBoxCorners((dir / "box.txt").string()); }, "needs 8 corners");
  expectKittiError([&] { KittiDrive::open((dir / "nodrive").string()); }, "no such drive folder");
  expectKittiError([&] { KittiDrive::open(dir.string()); }, "no velodyne_points/data");
  fs::remove_all(dir);
}

TEST(Kitti, KittiCarsExportsPcnLayoutAndReadsItBack) {
  SyntheticDrive synthetic;
  const KittiDrive drive = KittiDrive::open(synthetic.drive.string());
  const fs::path out = synthetic.root / "kitti_cars";
  const KittiCarExport summary = exportKittiCars(drive, out.string());
  ASSERT_GT(summary.cars, 0u);
  const KittiCarSet set = KittiCarSet::open(out.string());
  ASSERT_EQ(set.cars.size(), summary.cars);
  EXPECT_EQ(set.tracklets.size(), summary.tracklets);
  std::size_t listed = 0;
  for (const auto& tracklet : set.tracklets) {
    listed += tracklet.size();
    for (std::size_t i = 1; i < tracklet.size(); ++i) {
      int f0, f1, j;
      std::sscanf(tracklet[i - 1].c_str(), "frame_%d_car_%d", &f0, &j);
      std::sscanf(tracklet[i].c_str(), "frame_%d_car_%d", &f1, &j);
      EXPECT_LT(f0, f1) << "tracklet files list cars in frame order";
    }
  }
  EXPECT_EQ(listed, set.cars.size());
  for (std::size_t i = 0; i < set.cars.size(); ++i) {
    const PointCloud cloud = set.cloud(i);
    ASSERT_FALSE(cloud.empty());
    const OrientedBox box = OrientedBox::fromCorners(set.cars[i].corners);
    for (const auto& p : cloud)
      EXPECT_TRUE(box.contains(p, 1e-4));
    // Only cars in front of the camera (IN_IMAGE or TRUNCATED) are exported.
    EXPECT_GT(box.center.x(), 0.0);
  }
  // With a ground clearance the same cars lose the road under their boxes and nothing above it.
  const fs::path clear_out = synthetic.root / "kitti_cars_clear";
  const BoxCrop clear{0.0, 0.05};
  exportKittiCars(drive, clear_out.string(), clear);
  const KittiCarSet cleared = KittiCarSet::open(clear_out.string());
  std::size_t pcn_points = 0, kept_points = 0;
  for (const auto& c : set.cars)
    pcn_points += loadPointCloud(c.cloud_path).size();
  for (std::size_t i = 0; i < cleared.cars.size(); ++i) {
    const OrientedBox box = OrientedBox::fromCorners(cleared.cars[i].corners);
    for (const auto& p : cleared.cloud(i)) {
      EXPECT_GE(p.z(), box.center.z() - box.height / 2 + 0.05 - 1e-4);
      ++kept_points;
    }
  }
  EXPECT_LE(cleared.cars.size(), set.cars.size());
  EXPECT_LT(kept_points, pcn_points);
  EXPECT_THROW(exportKittiCars(drive, clear_out.string(), BoxCrop{0.0, -1.0}),
               std::invalid_argument);
}

TEST(Kitti, Kitti2BagWritesTheLayoutTracksAndObjects) {
  SyntheticDrive synthetic;
  const KittiDrive drive = KittiDrive::open(synthetic.drive.string());
  const fs::path bag_path = synthetic.root / "drive.bag";
  writeKittiBag(drive, bag_path.string());
  rosbag::Bag bag(bag_path.string(), rosbag::bagmode::Read);
  std::size_t clouds = 0, object_arrays = 0, objects = 0, world_poses = 0, fixes = 0, imus = 0;
  for (const auto& m : rosbag::View(bag)) {
    if (auto cloud = m.instantiate<sensor_msgs::PointCloud2>()) {
      EXPECT_EQ(cloud->header.frame_id, "velo_link");
      EXPECT_EQ(cloud->point_step, 16u);
      EXPECT_NEAR(cloud->header.stamp.toSec(), drive.timestamps[clouds], 1e-6);
      ++clouds;
    } else if (auto tf = m.instantiate<tf2_msgs::TFMessage>(); tf && m.getTopic() == "/tf") {
      // world -> base_link from the OXTS packet of the same sweep.
      ASSERT_EQ(tf->transforms.size(), 1u);
      const auto& pose = tf->transforms[0];
      EXPECT_EQ(pose.header.frame_id, "world");
      EXPECT_EQ(pose.child_frame_id, "base_link");
      EXPECT_NEAR(pose.header.stamp.toSec(), drive.timestamps[world_poses], 1e-6);
      EXPECT_NEAR(pose.transform.translation.x, 0.8 * static_cast<double>(world_poses), 1e-4);
      EXPECT_NEAR(pose.transform.rotation.w, 1.0, 1e-9);
      ++world_poses;
    } else if (tf) {
      ASSERT_EQ(m.getTopic(), "/tf_static");
      ASSERT_TRUE(m.getConnectionHeader());
      EXPECT_EQ((*m.getConnectionHeader())["latching"], "1");  // written once: latched
      EXPECT_NEAR(tf->transforms[1].transform.translation.x, 0.81,
                  0.01);  // inverse of T = (-0.809, ...)
      EXPECT_NEAR(tf->transforms[1].transform.translation.z, 0.80, 0.02);
    } else if (auto fix = m.instantiate<sensor_msgs::NavSatFix>()) {
      EXPECT_EQ(fix->header.frame_id, "imu_link");
      EXPECT_NEAR(fix->latitude, 49.011, 1e-6);  // the simulated world's origin, driving east
      EXPECT_GT(fix->longitude, 8.4229 - 1e-9);
      EXPECT_NEAR(fix->position_covariance[0], 0.02 * 0.02, 1e-12);
      ++fixes;
    } else if (auto imu = m.instantiate<sensor_msgs::Imu>()) {
      EXPECT_EQ(imu->header.frame_id, "imu_link");
      EXPECT_NEAR(imu->orientation.w, 1.0, 1e-9);  // level, heading east
      ++imus;
    } else if (auto array = m.instantiate<lidar_completion::SegmentedObjectArray>()) {
      ++object_arrays;
      for (const auto& o : array->objects) {
        ++objects;
        EXPECT_EQ(o.cloud.point_step, 16u);
        EXPECT_GT(o.cloud.width, 0u);
        EXPECT_EQ(o.object_class, "Car");
        EXPECT_GE(o.track_id, 0);
      }
    }
  }
  EXPECT_EQ(clouds, 4u);
  EXPECT_EQ(object_arrays, 4u);
  EXPECT_GT(objects, 0u);
  EXPECT_EQ(world_poses, 4u);
  EXPECT_EQ(fixes, 4u);
  EXPECT_EQ(imus, 4u);
  bag.close();
  // Without OXTS poses the bag has no world -> base_link.
  writeKittiBag(KittiDrive::open(synthetic.drive.string(), false), bag_path.string());
  rosbag::Bag plain(bag_path.string(), rosbag::bagmode::Read);
  EXPECT_EQ(rosbag::View(plain, rosbag::TopicQuery("/tf")).size(), 0u);
  EXPECT_EQ(rosbag::View(plain, rosbag::TopicQuery("/kitti/oxts/imu")).size(), 0u);
  EXPECT_EQ(rosbag::View(plain, rosbag::TopicQuery("/tf_static")).size(), 1u);
}

}  // namespace
}  // namespace lidar_completion

// A simulated drive written as a rosbag and read back with the rosbag API, as a user's tools
// would read a kitti2bag recording.
#include <gtest/gtest.h>
#include <lidar_completion/TrackedObjectArray.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "lidar_completion/ros/drive_bag.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

TEST(DriveBag, KittiLayoutTfAndStableTracks) {
  MeshLibraryConfig library_config;
  library_config.catalogue = std::string(LC_SOURCE_DIR) + "/config/meshes.yaml";
  library_config.sources = {"opencity"};
  const MeshLibrary library = MeshLibrary::load(library_config);
  std::vector<const LibraryMesh*> meshes;
  for (const auto& m : library.meshes())
    meshes.push_back(&m);
  DriveConfig config;
  config.frames = 12;
  config.lidar.num_threads = 2;
  config.lidar.azimuth_steps = 1000;  // a coarser sensor keeps the test fast
  const DriveSimulator drive(meshes,
                             loadLaserCalibration(std::string(LC_SOURCE_DIR) +
                                                  "/config/sensors/hdl64e_s2.1_calibration.json"),
                             config);
  const fs::path path =
      fs::temp_directory_path() / ("lc_drive_" + std::to_string(::getpid()) + ".bag");
  const DriveBagSummary summary = writeDriveBag(drive, path.string());
  EXPECT_EQ(summary.frames, 12u);

  rosbag::Bag bag(path.string(), rosbag::bagmode::Read);
  std::map<std::string, std::size_t> counts;
  for (const auto& m : rosbag::View(bag))
    ++counts[m.getTopic()];
  EXPECT_EQ(counts["/kitti/velo/pointcloud"], 12u);
  EXPECT_EQ(counts["/tf"], 12u);
  EXPECT_EQ(counts["/tf_static"], 1u);
  EXPECT_EQ(counts["/kitti/tracks"], 12u);

  std::vector<double> cloud_stamps, ego_x;
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery("/kitti/velo/pointcloud"))) {
    const auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
    ASSERT_TRUE(cloud);
    EXPECT_EQ(cloud->header.frame_id, "velo_link");
    EXPECT_EQ(cloud->height, 1u);
    EXPECT_EQ(cloud->point_step, 16u);
    EXPECT_FALSE(cloud->is_dense);
    ASSERT_EQ(cloud->fields.size(), 4u);
    const char* names[4] = {"x", "y", "z", "intensity"};
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(cloud->fields[i].name, names[i]);
      EXPECT_EQ(cloud->fields[i].offset, 4 * i);
      EXPECT_EQ(cloud->fields[i].datatype, sensor_msgs::PointField::FLOAT32);
    }
    EXPECT_EQ(cloud->data.size(), static_cast<std::size_t>(cloud->width) * cloud->point_step);
    EXPECT_GT(cloud->width, 30000u);
    // The ground is 1.73 m below the sensor: the lowest points of a sweep are there.
    float min_z = 1e9f;
    for (std::size_t i = 0; i < cloud->width; ++i) {
      float z;
      std::memcpy(&z, cloud->data.data() + 16 * i + 8, 4);
      min_z = std::min(min_z, z);
    }
    EXPECT_NEAR(min_z, -1.73, 0.1);
    cloud_stamps.push_back(cloud->header.stamp.toSec());
  }
  for (std::size_t i = 1; i < cloud_stamps.size(); ++i)
    EXPECT_NEAR(cloud_stamps[i] - cloud_stamps[i - 1], 0.1, 1e-6);

  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery("/tf_static"))) {
    // Written once, so latched: rosbag play re-sends it to nodes that subscribe late.
    ASSERT_TRUE(m.getConnectionHeader());
    EXPECT_EQ((*m.getConnectionHeader())["latching"], "1");
    const auto tf = m.instantiate<tf2_msgs::TFMessage>();
    ASSERT_EQ(tf->transforms.size(), 2u);
    EXPECT_EQ(tf->transforms[0].header.frame_id, "base_link");
    EXPECT_EQ(tf->transforms[0].child_frame_id, "imu_link");
    EXPECT_EQ(tf->transforms[1].header.frame_id, "imu_link");
    EXPECT_EQ(tf->transforms[1].child_frame_id, "velo_link");
    EXPECT_NEAR(tf->transforms[1].transform.translation.z, 0.80, 1e-9);
  }
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery("/tf"))) {
    const auto tf = m.instantiate<tf2_msgs::TFMessage>();
    ASSERT_EQ(tf->transforms.size(), 1u);
    EXPECT_EQ(tf->transforms[0].header.frame_id, "world");
    EXPECT_EQ(tf->transforms[0].child_frame_id, "base_link");
    ego_x.push_back(tf->transforms[0].transform.translation.x);
  }
  ASSERT_EQ(ego_x.size(), 12u);
  EXPECT_NEAR(ego_x[11] - ego_x[0], 8.0 * 1.1, 1e-6);  // 8 m/s for 1.1 s

  // Tracks: a parked car keeps its world position; ids are unique within a frame.
  std::map<std::int64_t, std::vector<Eigen::Vector2d>> world_positions;
  std::map<std::int64_t, std::string> classes;
  std::size_t frame = 0;
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery("/kitti/tracks"))) {
    const auto tracks = m.instantiate<lidar_completion::TrackedObjectArray>();
    EXPECT_EQ(tracks->header.frame_id, "velo_link");
    EXPECT_NEAR(tracks->header.stamp.toSec(), cloud_stamps[frame], 1e-9);
    std::set<std::int64_t> ids;
    for (const auto& o : tracks->objects) {
      EXPECT_TRUE(ids.insert(o.track_id).second);
      // velo_link -> world: the sensor is at ego + (0.81, -0.32) with yaw 0.
      world_positions[o.track_id].emplace_back(o.box_pose.position.x + ego_x[frame] + 0.81,
                                               o.box_pose.position.y - 0.32);
      if (classes.count(o.track_id)) {
        EXPECT_EQ(classes[o.track_id], o.object_class);
      }
      classes[o.track_id] = o.object_class;
      EXPECT_GT(o.box_size.x, o.box_size.y);
    }
    ++frame;
  }
  std::size_t parked_seen_throughout = 0;
  for (const auto& [id, positions] : world_positions) {
    const auto& object = drive.objects()[static_cast<std::size_t>(id)];
    if (object.speed != 0 || positions.size() != 12)
      continue;
    ++parked_seen_throughout;
    for (const auto& p : positions)
      EXPECT_NEAR((p - positions.front()).norm(), 0.0, 1e-6) << "track " << id;
  }
  EXPECT_GT(parked_seen_throughout, 5u);
  bag.close();
  fs::remove(path);
}

}  // namespace
}  // namespace lidar_completion

#include "lidar_completion/ros/drive_bag.h"

#include <geometry_msgs/TransformStamped.h>
#include <lidar_completion/TrackedObjectArray.h>
#include <rosbag/bag.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <cmath>
#include <cstring>

namespace lidar_completion {
namespace {

geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& parent, const std::string& child,
                                          const Eigen::Vector3d& t, double yaw) {
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = stamp;
  tf.header.frame_id = parent;
  tf.child_frame_id = child;
  tf.transform.translation.x = t.x();
  tf.transform.translation.y = t.y();
  tf.transform.translation.z = t.z();
  tf.transform.rotation.z = std::sin(yaw / 2);
  tf.transform.rotation.w = std::cos(yaw / 2);
  return tf;
}

sensor_msgs::PointCloud2 toCloud(const Sweep& sweep, const ros::Time& stamp) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.stamp = stamp;
  cloud.header.frame_id = "velo_link";
  cloud.height = 1;
  cloud.width = static_cast<std::uint32_t>(sweep.points.size());
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (std::uint32_t i = 0; i < 4; ++i) {
    sensor_msgs::PointField field;
    field.name = names[i];
    field.offset = 4 * i;
    field.datatype = sensor_msgs::PointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.is_bigendian = false;
  cloud.point_step = 16;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = false;
  cloud.data.resize(cloud.row_step);
  for (std::size_t i = 0; i < sweep.points.size(); ++i) {
    const float v[4] = {static_cast<float>(sweep.points[i].x()), static_cast<float>(sweep.points[i].y()),
                        static_cast<float>(sweep.points[i].z()), sweep.intensity[i]};
    std::memcpy(cloud.data.data() + 16 * i, v, sizeof v);
  }
  return cloud;
}

}  // namespace

DriveBagSummary writeDriveBag(const DriveSimulator& drive, const std::string& path,
                              const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(path + ": cannot write the bag (" + e.what() + ")");
  }
  bag.setCompression(rosbag::compression::LZ4);
  const DriveConfig& config = drive.config();
  DriveBagSummary summary;
  for (std::size_t k = 0; k < drive.frameCount(); ++k) {
    const DriveFrame frame = drive.frame(k);
    const ros::Time stamp(frame.stamp);
    if (k == 0) {
      tf2_msgs::TFMessage statics;
      statics.transforms.push_back(transform(stamp, "base_link", "imu_link", Eigen::Vector3d::Zero(), 0));
      statics.transforms.push_back(transform(stamp, "imu_link", "velo_link", config.velo_in_imu, 0));
      bag.write("/tf_static", stamp, statics);
    }
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(transform(stamp, "world", "base_link", frame.ego_position, frame.ego_yaw));
    bag.write("/tf", stamp, tf);
    bag.write("/kitti/velo/pointcloud", stamp, toCloud(frame.sweep, stamp));
    lidar_completion::TrackedObjectArray tracks;
    tracks.header.stamp = stamp;
    tracks.header.frame_id = "velo_link";
    for (const auto& o : frame.objects) {
      lidar_completion::TrackedObject t;
      t.box_pose.position.x = o.box.center.x();
      t.box_pose.position.y = o.box.center.y();
      t.box_pose.position.z = o.box.center.z();
      t.box_pose.orientation.z = std::sin(o.box.yaw / 2);
      t.box_pose.orientation.w = std::cos(o.box.yaw / 2);
      t.box_size.x = o.box.length;
      t.box_size.y = o.box.width;
      t.box_size.z = o.box.height;
      t.object_class = o.object_class;
      t.track_id = o.track_id;
      tracks.objects.push_back(t);
    }
    bag.write("/kitti/tracks", stamp, tracks);
    ++summary.frames;
    summary.points += frame.sweep.points.size();
    summary.tracked_objects += tracks.objects.size();
    if (progress) progress(k + 1, drive.frameCount());
  }
  bag.close();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace lidar_completion

#include "lidar_completion/ros/drive_bag.h"

#include "lidar_completion/ros/cloud_conversion.h"

#include <geometry_msgs/TransformStamped.h>
#include <lidar_completion/SegmentedObjectArray.h>
#include <lidar_completion/TrackedObjectArray.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <boost/make_shared.hpp>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstring>

namespace lidar_completion {
namespace {

geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& parent,
                                          const std::string& child, const Eigen::Vector3d& t,
                                          double yaw) {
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

geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& parent,
                                          const std::string& child, const RigidTransform& pose) {
  geometry_msgs::TransformStamped tf = transform(stamp, parent, child, pose.translation, 0);
  const Eigen::Quaterniond q(pose.rotation);
  tf.transform.rotation.x = q.x();
  tf.transform.rotation.y = q.y();
  tf.transform.rotation.z = q.z();
  tf.transform.rotation.w = q.w();
  return tf;
}

/// kitti2bag's cloud layout: x y z intensity, FLOAT32 at 0/4/8/12, point_step 16, is_dense false.
sensor_msgs::PointCloud2 toCloud(const PointCloud& points, const std::vector<float>& intensity,
                                 const ros::Time& stamp) {
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = "velo_link";
  sensor_msgs::PointCloud2 cloud = toMessage(points, header, &intensity);
  cloud.is_dense = false;  // as kitti2bag writes it
  return cloud;
}

lidar_completion::TrackedObject tracked(const OrientedBox& box, const std::string& object_class,
                                        std::int64_t track_id) {
  lidar_completion::TrackedObject t;
  boxToMessage(box, t.box_pose, t.box_size);
  t.object_class = object_class;
  t.track_id = track_id;
  return t;
}

/// /tf_static is written once, so it must be latched, as `rosbag record` keeps it from a live
/// static broadcaster: `rosbag play` then re-sends it to subscribers that connect late (a node
/// still loading its model when the bag starts would otherwise never get velo_link).
boost::shared_ptr<ros::M_string> latchedConnection() {
  // A connection header given to Bag::write replaces the one it would make: type, md5sum and
  // definition must be in it too.
  using Message = tf2_msgs::TFMessage;
  auto header = boost::make_shared<ros::M_string>();
  (*header)["type"] = ros::message_traits::datatype<Message>();
  (*header)["md5sum"] = ros::message_traits::md5sum<Message>();
  (*header)["message_definition"] = ros::message_traits::definition<Message>();
  (*header)["latching"] = "1";
  (*header)["callerid"] = "/lidar_completion_bag_writer";
  return header;
}

/// kitti2bag's /kitti/oxts/gps/fix: the packet's position, its pos_accuracy as the east, north
/// and up standard deviation (an approximation: OXTS reports one figure for north and east).
sensor_msgs::NavSatFix gpsFix(const OxtsPacket& p, const ros::Time& stamp) {
  sensor_msgs::NavSatFix fix;
  fix.header.stamp = stamp;
  fix.header.frame_id = "imu_link";
  fix.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  fix.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  fix.latitude = p.lat;
  fix.longitude = p.lon;
  fix.altitude = p.alt;
  const double variance = positionAccuracy(p) * positionAccuracy(p);
  fix.position_covariance = {variance, 0, 0, 0, variance, 0, 0, 0, variance};
  fix.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
  return fix;
}

/// kitti2bag's /kitti/oxts/imu: orientation in the OXTS world (east-north-up), rates and
/// accelerations in imu_link (forward, left, up: wf wl wu, af al au); covariances unknown (0).
sensor_msgs::Imu imuMessage(const OxtsPacket& p, const RigidTransform& pose,
                            const ros::Time& stamp) {
  sensor_msgs::Imu imu;
  imu.header.stamp = stamp;
  imu.header.frame_id = "imu_link";
  const Eigen::Quaterniond q(pose.rotation);
  imu.orientation.x = q.x();
  imu.orientation.y = q.y();
  imu.orientation.z = q.z();
  imu.orientation.w = q.w();
  imu.angular_velocity.x = p.rest[kWf];
  imu.angular_velocity.y = p.rest[kWl];
  imu.angular_velocity.z = p.rest[kWu];
  imu.linear_acceleration.x = p.rest[kAf];
  imu.linear_acceleration.y = p.rest[kAl];
  imu.linear_acceleration.z = p.rest[kAu];
  return imu;
}

void openForWriting(rosbag::Bag& bag, const std::string& path) {
  try {
    bag.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(path + ": cannot write the bag (" + e.what() + ")");
  }
  bag.setCompression(rosbag::compression::LZ4);
}

}  // namespace

DriveBagSummary writeDriveBag(const DriveSimulator& drive, const std::string& path,
                              const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  rosbag::Bag bag;
  openForWriting(bag, path);
  const DriveConfig& config = drive.config();
  DriveBagSummary summary;
  for (std::size_t k = 0; k < drive.frameCount(); ++k) {
    const DriveFrame frame = drive.frame(k);
    const ros::Time stamp(frame.stamp);
    if (k == 0) {
      tf2_msgs::TFMessage statics;
      statics.transforms.push_back(
          transform(stamp, "base_link", "imu_link", Eigen::Vector3d::Zero(), 0));
      statics.transforms.push_back(
          transform(stamp, "imu_link", "velo_link", config.velo_in_imu, 0));
      bag.write("/tf_static", stamp, statics, latchedConnection());
    }
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(
        transform(stamp, "world", "base_link", frame.ego_position, frame.ego_yaw));
    bag.write("/tf", stamp, tf);
    bag.write("/kitti/velo/pointcloud", stamp,
              toCloud(frame.sweep.points, frame.sweep.intensity, stamp));
    lidar_completion::TrackedObjectArray tracks;
    tracks.header.stamp = stamp;
    tracks.header.frame_id = "velo_link";
    for (const auto& o : frame.objects)
      // KITTI names every simulated vehicle Car, as writeKittiRawDrive does; the mesh class
      // (car, van, pickup, suv) stays in the data set index.
      tracks.objects.push_back(tracked(o.box, "Car", o.track_id));
    bag.write("/kitti/tracks", stamp, tracks);
    ++summary.frames;
    summary.points += frame.sweep.points.size();
    summary.tracked_objects += tracks.objects.size();
    if (progress)
      progress(k + 1, drive.frameCount());
  }
  bag.close();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

DriveBagSummary writeKittiBag(const KittiDrive& drive, const std::string& path,
                              const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  rosbag::Bag bag;
  openForWriting(bag, path);
  DriveBagSummary summary;
  const std::size_t frames = drive.velodyne_files.size();
  for (std::size_t f = 0; f < frames; ++f) {
    const ros::Time stamp(drive.timestamps[f]);
    if (f == 0) {
      tf2_msgs::TFMessage statics;
      statics.transforms.push_back(
          transform(stamp, "base_link", "imu_link", Eigen::Vector3d::Zero(), 0));
      // The pose of velo_link in imu_link is the inverse of calib_imu_to_velo (p_velo = R p_imu +
      // T).
      statics.transforms.push_back(
          transform(stamp, "imu_link", "velo_link", drive.imu_to_velo.inverse()));
      bag.write("/tf_static", stamp, statics, latchedConnection());
    }
    if (!drive.imu_poses.empty()) {
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(transform(stamp, "world", "base_link", drive.imu_poses[f]));
      bag.write("/tf", stamp, tf);
    }
    if (f < drive.oxts.size() && f < drive.imu_poses.size()) {
      bag.write("/kitti/oxts/gps/fix", stamp, gpsFix(drive.oxts[f], stamp));
      bag.write("/kitti/oxts/imu", stamp, imuMessage(drive.oxts[f], drive.imu_poses[f], stamp));
    }
    const KittiSweep sweep = readKittiVelodyne(drive.velodyne_files[f]);
    sensor_msgs::PointCloud2 cloud = toCloud(sweep.points, sweep.reflectance, stamp);
    bag.write("/kitti/velo/pointcloud", stamp, cloud);
    lidar_completion::TrackedObjectArray tracks;
    lidar_completion::SegmentedObjectArray objects;
    tracks.header = objects.header = cloud.header;
    for (std::size_t k = 0; k < drive.tracklets.size(); ++k) {
      const Tracklet& t = drive.tracklets[k];
      if (!t.covers(static_cast<int>(f)))
        continue;
      const OrientedBox box = t.box(static_cast<int>(f));
      tracks.objects.push_back(tracked(box, t.object_type, static_cast<std::int64_t>(k)));
      PointCloud inside;
      std::vector<float> intensity;
      for (std::size_t i = 0; i < sweep.points.size(); ++i) {
        if (box.contains(sweep.points[i])) {
          inside.push_back(sweep.points[i]);
          intensity.push_back(sweep.reflectance[i]);
        }
      }
      if (inside.empty())
        continue;
      lidar_completion::SegmentedObject object;
      object.header = cloud.header;
      object.cloud = toCloud(inside, intensity, stamp);
      boxToMessage(box, object.box_pose, object.box_size);
      object.object_class = t.object_type;
      object.track_id = static_cast<std::int64_t>(k);
      objects.objects.push_back(object);
    }
    bag.write("/kitti/tracks", stamp, tracks);
    bag.write("/kitti/objects", stamp, objects);
    ++summary.frames;
    summary.points += sweep.points.size();
    summary.tracked_objects += tracks.objects.size();
    if (progress)
      progress(f + 1, frames);
  }
  bag.close();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace lidar_completion

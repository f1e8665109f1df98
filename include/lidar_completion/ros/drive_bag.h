#pragma once
/// Writing simulated drives and KITTI raw drives as real rosbag files in kitti2bag's layout (the
/// ROS side of the data tools; kept in its own target so the rest of the CLI stays ROS-free).
///
/// Topics:
///   /kitti/velo/pointcloud  sensor_msgs/PointCloud2, frame velo_link, fields x y z intensity
///                           (FLOAT32 at 0/4/8/12), point_step 16, height 1, is_dense false
///   /tf_static              base_link -> imu_link (identity), imu_link -> velo_link
///   /tf                     world -> base_link, one per sweep (a KITTI drive: from its OXTS
///                           packets, world east-north-up at the first one; none without oxts/)
///   /kitti/tracks           lidar_completion/TrackedObjectArray, boxes in velo_link
///   /kitti/oxts/gps/fix     sensor_msgs/NavSatFix, frame imu_link (KITTI drives with oxts/)
///   /kitti/oxts/imu         sensor_msgs/Imu, frame imu_link (KITTI drives with oxts/)

#include <functional>
#include <string>

#include "lidar_completion/sim/drive.h"
#include "lidar_completion/sim/kitti.h"

namespace lidar_completion {

struct DriveBagSummary {
  std::size_t frames = 0, points = 0, tracked_objects = 0;
  double seconds = 0;
};

/// Simulates every frame and writes the bag (overwriting `path`). Throws std::runtime_error when
/// the bag cannot be written.
DriveBagSummary writeDriveBag(const DriveSimulator& drive, const std::string& path,
                              const std::function<void(std::size_t, std::size_t)>& progress = {});

/// A KITTI raw drive as a bag in the same layout (kitti2bag's, with reflectance as intensity),
/// plus /kitti/objects (lidar_completion/SegmentedObjectArray): per tracklet covering the frame,
/// the points inside its box. Without calib_imu_to_velo.txt, imu_link -> velo_link is identity;
/// /tf world -> base_link comes from drive.imu_poses (none when they are empty).
DriveBagSummary writeKittiBag(const KittiDrive& drive, const std::string& path,
                              const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace lidar_completion

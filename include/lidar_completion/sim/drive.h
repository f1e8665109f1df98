#pragma once
/// A simulated KITTI-like drive: the ego car drives along a straight street past parked cars
/// (both kerbs) and oncoming traffic, with poles (and, as an option, street clutter); one HDL-64E
/// sweep per frame at 10 Hz.
///
/// Frames (as in KITTI raw / kitti2bag): world (fixed, z = 0 on the ground), base_link = imu_link
/// (on the ego car, 0.93 m above the ground, x forward, z up), velo_link (the sensor, 1.73 m above
/// the ground). Boxes of the frame are given in velo_link.

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_completion/sim/scene.h"

namespace lidar_completion {

struct DriveConfig {
  std::size_t frames = 50;
  std::uint64_t seed = 1;
  double ego_speed = 8.0;          ///< m/s along world +x
  double parked_spacing = 7.0;     ///< metres between parked cars along a kerb (mean)
  double street_half_width = 5.5;  ///< kerb distance from the ego lane centre
  std::size_t oncoming_cars = 4;
  double oncoming_speed = 10.0;  ///< m/s along world -x
  double imu_height = 0.93;      ///< base_link/imu_link above the ground
  /// velo_link in imu_link (the inverse of KITTI 2011_09_26's calib_imu_to_velo translation).
  Eigen::Vector3d velo_in_imu{0.81, -0.32, 0.80};
  double start_time = 1317021000.0;  ///< first stamp (s since epoch): KITTI's 2011 wall clock
  /// Street clutter beside the parked cars (off by default, so that the default drive and the
  /// data made from it do not change): pedestrians on the pavement, hedges and low garden walls
  /// behind it and building fronts further back. None of it is tracked; it is what a cluster
  /// segmenter must not call a car.
  bool clutter = false;
  LidarConfig lidar;
  void validate() const;
};

struct DriveObject {
  int track_id;
  std::string object_class;
  OrientedBox box_world;
  const LibraryMesh* mesh;
  double speed;  ///< m/s along the box heading
};

/// One piece of street clutter (drive frame: world).
struct ClutterObject {
  std::string kind;  ///< pedestrian | hedge | garden_wall | building
  OrientedBox box_world;
};

struct DriveFrame {
  std::size_t index = 0;
  double stamp = 0;              ///< seconds
  Eigen::Vector3d ego_position;  ///< base_link in world
  double ego_yaw = 0;
  Sweep sweep;                       ///< velo_link frame
  std::vector<SceneObject> objects;  ///< boxes in velo_link, within max_range of the sensor
};

class DriveSimulator {
 public:
  DriveSimulator(const std::vector<const LibraryMesh*>& meshes,
                 std::vector<LaserCalibration> lasers, DriveConfig config);
  std::size_t frameCount() const { return config_.frames; }
  /// Frame k (any order; deterministic for the seed).
  DriveFrame frame(std::size_t k) const;
  const DriveConfig& config() const { return config_; }
  const std::vector<DriveObject>& objects() const { return objects_; }
  const std::vector<ClutterObject>& clutter() const { return clutter_; }

 private:
  DriveConfig config_;
  LidarSimulator lidar_;
  std::vector<DriveObject> objects_;
  std::vector<Eigen::Vector2d> poles_;
  std::vector<ClutterObject> clutter_;

  void placeClutter(double x_begin, double x_end);
};

/// Writes the drive in KITTI's raw layout under `root` (a date folder): the drive folder
/// <root>/<name>/ with velodyne_points/data/*.bin and timestamps.txt, oxts/data/*.txt and
/// timestamps.txt (the exact ego pose, the world placed near Karlsruhe), tracklet_labels.xml
/// (every object within `tracklet_range` metres, truncation IN_IMAGE in front of the sensor,
/// OUT_IMAGE behind it), and <root>/calib_imu_to_velo.txt. Returns the drive folder.
std::string writeKittiRawDrive(const DriveSimulator& drive, const std::string& root,
                               const std::string& name = "2011_09_26_drive_0001_sync",
                               double tracklet_range = 40.0);

}  // namespace lidar_completion

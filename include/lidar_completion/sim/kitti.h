#pragma once
/// Readers and writers of real KITTI data: raw drives (velodyne .bin sweeps, timestamps,
/// tracklet_labels.xml, calibration text) and PCN's KITTI car layout (cars/, bboxes/,
/// tracklets/). Parse errors name the file and the line.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

/// A file of a KITTI data set that cannot be used: "file:line: problem".
class KittiFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One velodyne .bin: float32 x, y, z, reflectance per point (velodyne frame, metres).
struct KittiSweep {
  PointCloud points;
  std::vector<float> reflectance;
};
KittiSweep readKittiVelodyne(const std::string& path);
void writeKittiVelodyne(const std::string& path, const KittiSweep& sweep);

/// timestamps.txt ("2011-09-26 13:02:25.964389445" per line) as seconds since the epoch (UTC).
std::vector<double> readKittiTimestamps(const std::string& path);
/// One line of timestamps.txt for `seconds` since the epoch (UTC), without the newline.
std::string formatKittiTimestamp(double seconds);

/// A rigid transform of a calibration file: p_to = R p_from + T.
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  RigidTransform inverse() const {
    return {rotation.transpose(), -rotation.transpose() * translation};
  }
};
/// calib_imu_to_velo.txt / calib_velo_to_cam.txt: "R: 9 numbers" and "T: 3 numbers".
RigidTransform readKittiRigidCalibration(const std::string& path);

/// One pose of a tracklet (velodyne frame): (tx, ty, tz) is the centre of the box's bottom face.
struct TrackletPose {
  double tx = 0, ty = 0, tz = 0, rx = 0, ry = 0, rz = 0;
  int state = 0, occlusion = 0, truncation = 0;
};
struct Tracklet {
  std::string object_type;  ///< "Car", "Van", "Truck", "Pedestrian", ...
  double h = 0, w = 0, l = 0;
  int first_frame = 0;
  std::vector<TrackletPose> poses;
  /// The upright box at frame `frame` (which must lie in [first_frame, first_frame + poses)).
  OrientedBox box(int frame) const;
  bool covers(int frame) const {
    return frame >= first_frame && frame < first_frame + static_cast<int>(poses.size());
  }
};
/// KITTI truncation states; TrackletPose::truncation holds the file's integer (toInt).
enum class KittiTruncation : int { in_image = 0, truncated = 1, out_of_image = 2, unset = 99 };
constexpr int toInt(KittiTruncation t) {
  return static_cast<int>(t);
}

/// One OXTS packet of a raw drive (oxts/data/<frame>.txt: 30 numbers on one line, KITTI raw's
/// dataformat.txt). Only the pose is used; the other 24 values are kept as read.
struct OxtsPacket {
  double lat = 0, lon = 0, alt = 0;  ///< WGS84 degrees, degrees, metres
  /// Radians: roll 0 = level, left side up positive; pitch 0 = level, front down positive; yaw
  /// 0 = east, counter-clockwise positive.
  double roll = 0, pitch = 0, yaw = 0;
  /// Indexed by OxtsField: velocities (m/s), accelerations (m/s^2), angular rates (rad/s),
  /// accuracies (m, m/s) and the fix's modes.
  std::array<double, 24> rest{};
};
/// The index in OxtsPacket::rest of each field after yaw, in the file's order (north, east,
/// forward, left, up; x, y, z are the vehicle's axes in the devkit's dataformat.txt).
enum OxtsField : std::size_t {
  kVn,
  kVe,
  kVf,
  kVl,
  kVu,
  kAx,
  kAy,
  kAz,
  kAf,
  kAl,
  kAu,
  kWx,
  kWy,
  kWz,
  kWf,
  kWl,
  kWu,
  kPosAccuracy,
  kVelAccuracy,
  kNavstat,
  kNumsats,
  kPosmode,
  kVelmode,
  kOrimode
};
OxtsPacket readKittiOxts(const std::string& path);
void writeKittiOxts(const std::string& path, const OxtsPacket& packet);

/// The KITTI devkit's local frame for OXTS positions: a Mercator projection scaled by the cosine
/// of the origin's latitude, translated so that the origin is at (0, 0, 0). x is east, y north,
/// z up (metres); over a drive's few kilometres its scale error stays below 1e-3.
struct OxtsProjection {
  double lat0 = 0, lon0 = 0, alt0 = 0;  ///< the origin: degrees, degrees, metres
  Eigen::Vector3d toLocal(double lat, double lon, double alt) const;
  /// The inverse of toLocal: {lat, lon, alt}.
  Eigen::Vector3d toGeodetic(const Eigen::Vector3d& local) const;
};
/// pos_accuracy of a packet (metres, north and east; KITTI's dataformat.txt): a GNSS/INS fix's.
inline double positionAccuracy(const OxtsPacket& p) {
  return p.rest[kPosAccuracy];
}
/// imu_link's pose (p_world = R p_imu + T) per packet in the projection at the first packet: a
/// gravity-aligned east-north-up world with its origin at the first packet's position. R is
/// Rz(yaw) Ry(pitch) Rx(roll), as in the devkit's convertOxtsToPose.
std::vector<RigidTransform> oxtsPoses(const std::vector<OxtsPacket>& packets);
/// The packet that oxtsPoses turns into `pose` in `projection` (roll, pitch, yaw from R).
OxtsPacket oxtsPacket(const OxtsProjection& projection, const RigidTransform& pose);

/// tracklet_labels.xml as the KITTI devkit writes it (boost serialisation XML).
std::vector<Tracklet> readKittiTracklets(const std::string& path);
void writeKittiTracklets(const std::string& path, const std::vector<Tracklet>& tracklets);

/// A raw drive folder: <date>_drive_<n>_sync with velodyne_points/, tracklet_labels.xml and
/// oxts/; the calibration files are looked up in the drive folder, then in its parent (the date
/// folder).
struct KittiDrive {
  std::string directory;
  std::vector<std::string> velodyne_files;  ///< sorted
  std::vector<double> timestamps;           ///< one per sweep
  std::vector<Tracklet> tracklets;          ///< empty when the drive has no tracklet file
  RigidTransform imu_to_velo;
  bool has_imu_to_velo = false;
  /// imu_link in the OXTS world (oxtsPoses) at each sweep; empty without oxts/data or when not
  /// read. A sync drive has one packet per sweep; otherwise each sweep takes the packet nearest in
  /// time (oxts/timestamps.txt), which must lie within kMaxOxtsOffset of it.
  std::vector<RigidTransform> imu_poses;
  std::vector<OxtsPacket> oxts;  ///< the packet each pose comes from, one per sweep (or none)
  static constexpr double kMaxOxtsOffset = 0.05;  ///< seconds

  /// Throws KittiFormatError naming what is missing or malformed (the OXTS files too, with
  /// read_oxts).
  static KittiDrive open(const std::string& directory, bool read_oxts = true);
};

/// PCN's KITTI car layout.
struct KittiCar {
  std::string id;          ///< frame_<i>_car_<j>
  std::string cloud_path;  ///< cars/<id>.pcd, sensor frame
  BoxCorners corners;      ///< bboxes/<id>.txt, sensor frame
  int frame = 0, index_in_frame = 0;
};
struct KittiCarSet {
  std::vector<KittiCar> cars;
  /// tracklets/tracklet_<k>.txt: the car ids of one instance in frame order.
  std::vector<std::vector<std::string>> tracklets;

  static KittiCarSet open(const std::string& directory);
  /// The car's points (zero padding dropped).
  PointCloud cloud(std::size_t i) const;
};

struct KittiCarExport {
  std::size_t cars = 0, tracklets = 0, frames = 0;
};
/// Exports PCN's layout from a raw drive: objectType Car with truncation IN_IMAGE or TRUNCATED and
/// at least one point inside its box (under `crop`; the default is PCN's protocol); j counts the
/// exported cars of each frame.
KittiCarExport exportKittiCars(const KittiDrive& drive, const std::string& out_directory,
                               const BoxCrop& crop = {});

/// Reads 8 rows of "x y z".
BoxCorners readBoxCorners(const std::string& path);
void writeBoxCorners(const std::string& path, const BoxCorners& corners);

}  // namespace lidar_completion

#include "lidar_completion/sim/drive.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>

#include <random>
#include <stdexcept>
#include "lidar_completion/sim/kitti.h"

namespace lidar_completion {

void DriveConfig::validate() const {
  if (frames < 1)
    throw std::invalid_argument("drive: frames must be >= 1");
  if (!(ego_speed >= 0))
    throw std::invalid_argument("drive: ego_speed must be >= 0");
  if (!(parked_spacing > 2))
    throw std::invalid_argument("drive: parked_spacing must be > 2 m");
  if (!(street_half_width > 2))
    throw std::invalid_argument("drive: street_half_width must be > 2 m");
  if (!(imu_height > 0))
    throw std::invalid_argument("drive: imu_height must be > 0");
  lidar.validate();
}

DriveSimulator::DriveSimulator(const std::vector<const LibraryMesh*>& meshes,
                               std::vector<LaserCalibration> lasers, DriveConfig config)
    : config_(config), lidar_(std::move(lasers), config.lidar) {
  config_.validate();
  if (meshes.empty())
    throw std::invalid_argument("drive: no meshes");
  std::mt19937_64 rng(config_.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto pick = [&]() {
    return meshes[static_cast<std::size_t>(unit(rng) * static_cast<double>(meshes.size())) %
                  meshes.size()];
  };
  const double duration = static_cast<double>(config_.frames) / config_.lidar.rotation_hz;
  const double x_begin = -40, x_end = config_.ego_speed * duration + 60;
  int track = 0;
  // Parked cars along both kerbs, mostly nose to tail, some gaps.
  for (int side : {-1, 1}) {
    double x = x_begin + unit(rng) * config_.parked_spacing;
    while (x < x_end) {
      const LibraryMesh* mesh = pick();
      DriveObject o{track++, mesh->entry.object_class, mesh->box, mesh, 0.0};
      o.box_world.center = Eigen::Vector3d(
          x, side * (config_.street_half_width + (unit(rng) - 0.5) * 0.4), mesh->box.height / 2);
      o.box_world.yaw = (unit(rng) < 0.7 ? 0.0 : M_PI) + (unit(rng) - 0.5) * 0.1;
      objects_.push_back(o);
      x += mesh->box.length + config_.parked_spacing * (0.3 + unit(rng)) - 2.0;
    }
  }
  // Oncoming traffic in the other lane.
  for (std::size_t c = 0; c < config_.oncoming_cars; ++c) {
    const LibraryMesh* mesh = pick();
    DriveObject o{track++, mesh->entry.object_class, mesh->box, mesh, config_.oncoming_speed};
    o.box_world.center = Eigen::Vector3d(15 + 25.0 * static_cast<double>(c) + unit(rng) * 10, 2.8,
                                         mesh->box.height / 2);
    o.box_world.yaw = M_PI;
    objects_.push_back(o);
  }
  for (double x = x_begin; x < x_end; x += 12 + unit(rng) * 8) {
    poles_.emplace_back(x, (unit(rng) < 0.5 ? -1 : 1) * (config_.street_half_width + 1.6));
  }
  if (config_.clutter)
    placeClutter(x_begin, x_end);
}

void DriveSimulator::placeClutter(double x_begin, double x_end) {
  // Its own generator: the cars and poles of a seed are the same with and without clutter.
  std::mt19937_64 rng(config_.seed * 7919 + 17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto range = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  auto add = [&](const char* kind, double x, double y, double length, double width, double height) {
    OrientedBox box;
    box.center = Eigen::Vector3d(x, y, height / 2);
    box.length = length;
    box.width = width;
    box.height = height;
    clutter_.push_back({kind, box});
  };
  const double kerb = config_.street_half_width + 1.0;  // parked cars end ~1 m from their line
  for (int side : {-1, 1}) {
    for (double x = x_begin + range(0, 8); x < x_end; x += range(4, 14))
      add("pedestrian", x, side * (kerb + range(1.3, 2.5)), 0.3, 0.45, range(1.5, 1.9));
    // Front gardens: a hedge, a low wall or open, each 5-14 m long with gaps between.
    for (double x = x_begin; x < x_end;) {
      const double length = range(5, 14), kind = unit(rng);
      if (kind < 0.45) {
        const double depth = range(0.6, 1.2);
        add("hedge", x + length / 2, side * (kerb + 3.4 + depth / 2), length, depth,
            range(0.8, 1.7));
      } else if (kind < 0.8) {
        add("garden_wall", x + length / 2, side * (kerb + 3.6), length, 0.25, range(0.5, 1.4));
      }
      x += length + range(1.5, 4);
    }
    for (double x = x_begin; x < x_end;) {
      const double length = range(8, 20);
      add("building", x + length / 2, side * (kerb + 7.5), length, 0.4, range(4, 9));
      x += length + range(1, 5);
    }
  }
}

DriveFrame DriveSimulator::frame(std::size_t k) const {
  DriveFrame f;
  f.index = k;
  const double t = static_cast<double>(k) / config_.lidar.rotation_hz;
  f.stamp = config_.start_time + t;
  f.ego_position = Eigen::Vector3d(config_.ego_speed * t, 0, config_.imu_height);
  f.ego_yaw = 0;
  const Eigen::Vector3d sensor = f.ego_position + config_.velo_in_imu;  // yaw 0: no rotation
  const double mount_height = sensor.z();
  StreetScene scene(mount_height);
  const double reach = config_.lidar.max_range;
  for (const auto& o : objects_) {
    Eigen::Vector3d center = o.box_world.center;
    center.x() += std::cos(o.box_world.yaw) * o.speed * t;
    center.y() += std::sin(o.box_world.yaw) * o.speed * t;
    const Eigen::Vector3d local = center - sensor;
    if (std::hypot(local.x(), local.y()) > reach)
      continue;
    scene.addCar(*o.mesh, local.x(), local.y(), o.box_world.yaw - f.ego_yaw, o.track_id);
  }
  for (const auto& p : poles_) {
    if (std::hypot(p.x() - sensor.x(), p.y() - sensor.y()) < reach)
      scene.addPole(p.x() - sensor.x(), p.y() - sensor.y());
  }
  for (std::size_t c = 0; c < clutter_.size(); ++c) {
    const ClutterObject& o = clutter_[c];
    const Eigen::Vector3d at = o.box_world.center - sensor;
    if (std::hypot(at.x(), at.y()) - o.box_world.length / 2 > reach)
      continue;
    const OrientedBox& b = o.box_world;
    if (o.kind == "pedestrian")
      scene.addPedestrian(at.x(), at.y(), b.yaw, b.height);
    else if (o.kind == "hedge")
      scene.addHedge(at.x(), at.y(), b.yaw, b.length, b.height, b.width, config_.seed + c);
    else
      scene.addWall(at.x(), at.y(), b.yaw, b.length, b.height, b.width);
  }
  f.sweep = lidar_.sweep(scene.rays(), config_.seed * 1000003ull + k);
  f.objects = scene.objects();
  return f;
}

namespace {

/// The ego pose of a simulated frame as an exact OXTS packet: the drive's world (x east, y north)
/// placed at kDriveOrigin, velocities from the ego speed, an RTK fix's accuracies and modes.
OxtsPacket simulatedOxts(const DriveConfig& config, const DriveFrame& frame) {
  // Near Karlsruhe, where KITTI was recorded; the world's ground (z = 0) at 112 m.
  static const OxtsProjection kDriveOrigin{49.011, 8.4229, 112.0};
  RigidTransform pose;
  pose.rotation = Eigen::AngleAxisd(frame.ego_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation = frame.ego_position;
  OxtsPacket p = oxtsPacket(kDriveOrigin, pose);
  const double v = config.ego_speed;
  p.rest.fill(0);  // no acceleration, no turning
  p.rest[kVn] = v * std::sin(frame.ego_yaw);
  p.rest[kVe] = v * std::cos(frame.ego_yaw);
  p.rest[kVf] = v;
  p.rest[kPosAccuracy] = p.rest[kVelAccuracy] = 0.02;  // an RTK fix's
  p.rest[kNavstat] = 4;
  p.rest[kNumsats] = 10;
  p.rest[kPosmode] = p.rest[kVelmode] = 4;
  return p;
}

}  // namespace

std::string writeKittiRawDrive(const DriveSimulator& drive, const std::string& root,
                               const std::string& name, double tracklet_range) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(root) / name;
  fs::create_directories(dir / "velodyne_points" / "data");
  fs::create_directories(dir / "oxts" / "data");
  std::ofstream stamps(dir / "velodyne_points" / "timestamps.txt");
  std::ofstream oxts_stamps(dir / "oxts" / "timestamps.txt");
  std::map<int, Tracklet> tracklets;
  for (std::size_t f = 0; f < drive.frameCount(); ++f) {
    const DriveFrame frame = drive.frame(f);
    char file[32];
    std::snprintf(file, sizeof file, "%010zu", f);
    writeKittiVelodyne((dir / "velodyne_points" / "data" / (file + std::string(".bin"))).string(),
                       {frame.sweep.points, frame.sweep.intensity});
    stamps << formatKittiTimestamp(frame.stamp) << '\n';
    writeKittiOxts((dir / "oxts" / "data" / (file + std::string(".txt"))).string(),
                   simulatedOxts(drive.config(), frame));
    oxts_stamps << formatKittiTimestamp(frame.stamp) << '\n';
    for (const auto& o : frame.objects) {
      if (std::hypot(o.box.center.x(), o.box.center.y()) > tracklet_range)
        continue;
      Tracklet& t = tracklets[o.track_id];
      if (!t.poses.empty() &&
          t.first_frame + static_cast<int>(t.poses.size()) != static_cast<int>(f))
        continue;  // gaps end a tracklet
      if (t.poses.empty()) {
        t.object_type = "Car";
        t.l = o.box.length;
        t.w = o.box.width;
        t.h = o.box.height;
        t.first_frame = static_cast<int>(f);
      }
      TrackletPose p;
      p.tx = o.box.center.x();
      p.ty = o.box.center.y();
      p.tz = o.box.center.z() - o.box.height / 2;
      p.rz = o.box.yaw;
      p.truncation =
          toInt(o.box.center.x() > 0 ? KittiTruncation::in_image : KittiTruncation::out_of_image);
      t.poses.push_back(p);
    }
  }
  std::vector<Tracklet> list;
  for (auto& [id, t] : tracklets)
    list.push_back(t);
  writeKittiTracklets((dir / "tracklet_labels.xml").string(), list);
  const Eigen::Vector3d t =
      -drive.config().velo_in_imu;  // calib_imu_to_velo: p_velo = p_imu - velo_in_imu
  std::ofstream calib(fs::path(root) / "calib_imu_to_velo.txt");
  calib << "calib_time: simulated by lidar_completion\nR: 1 0 0 0 1 0 0 0 1\nT: " << t.x() << ' '
        << t.y() << ' ' << t.z() << "\n";
  return dir.string();
}

}  // namespace lidar_completion

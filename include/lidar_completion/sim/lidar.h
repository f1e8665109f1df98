#pragma once
/// A spinning multi-beam LiDAR (Velodyne HDL-64E from its calibration file) ray-cast with
/// Embree against a triangle scene. Sensor frame: x forward, y left, z up, metres; the sensor is
/// at the origin and the ground at z = -mount_height.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lidar_completion/core/point_cloud.h"
#include "lidar_completion/sim/mesh.h"

namespace lidar_completion {

struct LaserCalibration {
  int id = 0;
  double elevation = 0;       ///< radians, positive up (vert_correction)
  double azimuth_offset = 0;  ///< radians (rot_correction)
};

struct LidarConfig {
  double rotation_hz = 10.0;
  /// Firings per revolution and laser: 2083 at 10 Hz is the HDL-64E's 0.173 degree step
  /// (about 1.33 M points/s, 133k rays per sweep, of which ~120k return in a street scene).
  std::size_t azimuth_steps = 2083;
  double min_range = 0.9;  ///< metres: returns closer than this are dropped
  double max_range = 120.0;
  double range_noise_sigma = 0.02;  ///< metres, Gaussian
  double dropout = 0.05;            ///< probability that a return is lost
  double mount_height = 1.73;       ///< metres above the ground (KITTI)
  int num_threads = 1;
  void validate() const;
};

/// Per-laser elevations and azimuth offsets; reads the JSON of
/// shared/data/sensors/hdl64e_s2.1_calibration.json (`lasers[].vert_correction`,
/// `rot_correction`, radians). Throws std::runtime_error naming the file and the problem.
std::vector<LaserCalibration> loadLaserCalibration(const std::string& path);

/// One sweep. Parallel arrays, one entry per return.
struct Sweep {
  PointCloud points;                ///< sensor frame, metres
  std::vector<float> intensity;     ///< [0, 1]: reflectivity x |cos(incidence)|
  std::vector<std::int32_t> label;  ///< which scene geometry was hit (RayScene id)
  std::vector<std::uint8_t> ring;   ///< laser index
  std::vector<float> azimuth;       ///< radians
};

/// A static triangle scene for ray casting (Embree). Add geometry, then commit, then cast.
class RayScene {
 public:
  RayScene();
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Adds a mesh in the sensor frame; returns its label. `reflectivity` in [0, 1].
  std::int32_t add(const TriangleMesh& mesh, float reflectivity);
  /// An infinite-looking ground quad at height z (metres), side `half_extent` x 2.
  std::int32_t addGround(double z, double half_extent = 200.0, float reflectivity = 0.25f);
  void commit();

  struct Hit {
    bool hit = false;
    double distance = 0;
    std::int32_t label = -1;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  };
  Hit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
           double max_distance) const;
  float reflectivity(std::int32_t label) const {
    return reflectivity_[static_cast<std::size_t>(label)];
  }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<float> reflectivity_;
};

class LidarSimulator {
 public:
  LidarSimulator(std::vector<LaserCalibration> lasers, LidarConfig config);

  /// A full revolution against `scene`, noise and dropout drawn from `seed`.
  Sweep sweep(const RayScene& scene, std::uint64_t seed) const;
  /// Only the firings whose azimuth lies in [azimuth_min, azimuth_max] (radians, may wrap past
  /// pi): the same points a full sweep gives there, for data sets that need one object.
  Sweep sector(const RayScene& scene, double azimuth_min, double azimuth_max,
               std::uint64_t seed) const;

  const LidarConfig& config() const { return config_; }
  const std::vector<LaserCalibration>& lasers() const { return lasers_; }

 private:
  Sweep cast(const RayScene& scene, const std::vector<std::size_t>& steps,
             std::uint64_t seed) const;
  std::vector<LaserCalibration> lasers_;
  LidarConfig config_;
};

}  // namespace lidar_completion

#include "lidar_completion/sim/lidar.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "lidar_completion/core/hashing.h"
#include "lidar_completion/core/parallel.h"

namespace lidar_completion {
namespace {

/// A uniform number in (0, 1] from a counter (splitmix64 of seed and key).
double unitUniform(std::uint64_t seed, std::uint64_t key) {
  const std::uint64_t z = splitmix64Mix(seed * 0x9E3779B97F4A7C15ull + key + 0x632BE59BD9B4E019ull);
  return (static_cast<double>(z >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

}  // namespace

void LidarConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("lidar." + what); };
  if (!(rotation_hz > 0))
    fail("rotation_hz must be > 0");
  if (azimuth_steps < 1)
    fail("azimuth_steps must be >= 1");
  if (!(min_range >= 0) || !(max_range > min_range))
    fail("need 0 <= min_range < max_range");
  if (!(range_noise_sigma >= 0))
    fail("range_noise_sigma must be >= 0");
  if (!(dropout >= 0 && dropout < 1))
    fail("dropout must be in [0, 1)");
  if (!(mount_height > 0))
    fail("mount_height must be > 0");
  if (num_threads < 0)
    fail("num_threads must be >= 0");
}

std::vector<LaserCalibration> loadLaserCalibration(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + ": cannot open the LiDAR calibration");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.contains("lasers") || !j["lasers"].is_array() || j["lasers"].empty()) {
    throw std::runtime_error(path + ": no 'lasers' array");
  }
  std::vector<LaserCalibration> lasers;
  for (std::size_t i = 0; i < j["lasers"].size(); ++i) {
    const auto& l = j["lasers"][i];
    if (!l.contains("vert_correction") || !l["vert_correction"].is_number()) {
      throw std::runtime_error(path + ": lasers[" + std::to_string(i) +
                               "] has no numeric vert_correction");
    }
    LaserCalibration c;
    c.id = l.value("laser_id", static_cast<int>(i));
    c.elevation = l["vert_correction"].get<double>();
    c.azimuth_offset = l.value("rot_correction", 0.0);
    if (std::abs(c.elevation) > M_PI / 2 || std::abs(c.azimuth_offset) > M_PI) {
      throw std::runtime_error(path + ": lasers[" + std::to_string(i) +
                               "]: angles must be radians");
    }
    lasers.push_back(c);
  }
  return lasers;
}

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  bool committed = false;
  Impl() {
    device = rtcNewDevice("verbose=0");
    if (!device)
      throw std::runtime_error("Embree: cannot create a device");
    scene = rtcNewScene(device);
  }
  ~Impl() {
    if (scene)
      rtcReleaseScene(scene);
    if (device)
      rtcReleaseDevice(device);
  }
};

RayScene::RayScene() : impl_(std::make_unique<Impl>()) {}
RayScene::~RayScene() = default;

std::int32_t RayScene::add(const TriangleMesh& mesh, float reflectivity) {
  if (impl_->committed)
    throw std::logic_error("RayScene::add after commit");
  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      vertices[3 * i + c] = mesh.vertices[i][c];
  }
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      indices[3 * i + c] = mesh.triangles[i][static_cast<std::size_t>(c)];
  }
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(impl_->scene, geometry);
  rtcReleaseGeometry(geometry);
  reflectivity_.resize(id + 1, 0.0f);
  reflectivity_[id] = reflectivity;
  return static_cast<std::int32_t>(id);
}

std::int32_t RayScene::addGround(double z, double half_extent, float reflectivity) {
  TriangleMesh quad;
  const auto e = static_cast<float>(half_extent), h = static_cast<float>(z);
  quad.vertices = {{-e, -e, h}, {e, -e, h}, {e, e, h}, {-e, e, h}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  return add(quad, reflectivity);
}

void RayScene::commit() {
  rtcCommitScene(impl_->scene);
  impl_->committed = true;
}

RayScene::Hit RayScene::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double max_distance) const {
  if (!impl_->committed)
    throw std::logic_error("RayScene::cast before commit");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(direction.x());
  rh.ray.dir_y = static_cast<float>(direction.y());
  rh.ray.dir_z = static_cast<float>(direction.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = static_cast<float>(max_distance);
  rh.ray.mask = std::numeric_limits<unsigned>::max();
  rh.ray.flags = 0;
  rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  Hit hit;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
    return hit;
  hit.hit = true;
  hit.distance = rh.ray.tfar;
  hit.label = static_cast<std::int32_t>(rh.hit.geomID);
  hit.normal = Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
  return hit;
}

LidarSimulator::LidarSimulator(std::vector<LaserCalibration> lasers, LidarConfig config)
    : lasers_(std::move(lasers)), config_(config) {
  config_.validate();
  if (lasers_.empty())
    throw std::invalid_argument("LiDAR simulator: no lasers");
}

Sweep LidarSimulator::sweep(const RayScene& scene, std::uint64_t seed) const {
  std::vector<std::size_t> steps(config_.azimuth_steps);
  for (std::size_t s = 0; s < steps.size(); ++s)
    steps[s] = s;
  return cast(scene, steps, seed);
}

Sweep LidarSimulator::sector(const RayScene& scene, double azimuth_min, double azimuth_max,
                             std::uint64_t seed) const {
  std::vector<std::size_t> steps;
  const double two_pi = 2 * M_PI;
  double width = std::fmod(azimuth_max - azimuth_min, two_pi);
  if (width < 0)
    width += two_pi;
  for (std::size_t s = 0; s < config_.azimuth_steps; ++s) {
    const double azimuth =
        two_pi * static_cast<double>(s) / static_cast<double>(config_.azimuth_steps);
    double offset = std::fmod(azimuth - azimuth_min, two_pi);
    if (offset < 0)
      offset += two_pi;
    if (offset <= width)
      steps.push_back(s);
  }
  return cast(scene, steps, seed);
}

Sweep LidarSimulator::cast(const RayScene& scene, const std::vector<std::size_t>& steps,
                           std::uint64_t seed) const {
  // Noise and dropout of each ray are a function of (seed, firing, laser) alone, so a sweep does
  // not depend on the thread count, and a sector gives the points a full sweep gives there.
  constexpr std::size_t kBlock = 64;
  const std::size_t blocks = (steps.size() + kBlock - 1) / kBlock;
  std::vector<Sweep> parts(blocks);
  const int threads = config_.num_threads > 0 ? config_.num_threads : 1;
  parallelFor(blocks, threads, [&](std::size_t block) {
    Sweep& part = parts[block];
    const std::size_t end = std::min(steps.size(), (block + 1) * kBlock);
    for (std::size_t i = block * kBlock; i < end; ++i) {
      const double base =
          2 * M_PI * static_cast<double>(steps[i]) / static_cast<double>(config_.azimuth_steps);
      for (std::size_t l = 0; l < lasers_.size(); ++l) {
        const double azimuth = base + lasers_[l].azimuth_offset;
        const double ce = std::cos(lasers_[l].elevation);
        const Eigen::Vector3d direction(ce * std::cos(azimuth), ce * std::sin(azimuth),
                                        std::sin(lasers_[l].elevation));
        const RayScene::Hit hit = scene.cast(Eigen::Vector3d::Zero(), direction, config_.max_range);
        const std::uint64_t key = (steps[i] * lasers_.size() + l) * 3;
        const double u = unitUniform(seed, key), u1 = unitUniform(seed, key + 1),
                     u2 = unitUniform(seed, key + 2);
        // Box-Muller: a standard normal from two uniforms in (0, 1].
        const double n =
            config_.range_noise_sigma * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
        if (!hit.hit || u < config_.dropout)
          continue;
        const double range = hit.distance + n;
        if (range < config_.min_range || range > config_.max_range)
          continue;
        part.points.push_back(direction * range);
        const double cosine = std::abs(hit.normal.dot(direction));
        part.intensity.push_back(static_cast<float>(scene.reflectivity(hit.label) * cosine));
        part.label.push_back(hit.label);
        part.ring.push_back(static_cast<std::uint8_t>(l));
        part.azimuth.push_back(static_cast<float>(std::atan2(direction.y(), direction.x())));
      }
    }
  });
  Sweep sweep;
  for (auto& p : parts) {
    sweep.points.insert(sweep.points.end(), p.points.begin(), p.points.end());
    sweep.intensity.insert(sweep.intensity.end(), p.intensity.begin(), p.intensity.end());
    sweep.label.insert(sweep.label.end(), p.label.begin(), p.label.end());
    sweep.ring.insert(sweep.ring.end(), p.ring.begin(), p.ring.end());
    sweep.azimuth.insert(sweep.azimuth.end(), p.azimuth.begin(), p.azimuth.end());
  }
  return sweep;
}

}  // namespace lidar_completion

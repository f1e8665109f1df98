#include "lidar_completion/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace lidar_completion {

void SceneConfig::validate() const {
  if (min_cars > max_cars)
    throw std::invalid_argument("scene: min_cars > max_cars");
  if (!(min_distance > 0) || !(max_distance > min_distance)) {
    throw std::invalid_argument("scene: need 0 < min_distance < max_distance");
  }
  if (!(clearance >= 0))
    throw std::invalid_argument("scene: clearance must be >= 0");
}

StreetScene::StreetScene(double mount_height)
    : ground_z_(-mount_height), rays_(std::make_unique<RayScene>()) {
  rays_->addGround(ground_z_);
}

const SceneObject& StreetScene::addCar(const LibraryMesh& mesh, double x, double y, double yaw,
                                       int track_id) {
  if (committed_)
    throw std::logic_error("StreetScene: add after the scene was built");
  SceneObject object;
  object.track_id = track_id;
  object.object_class = mesh.entry.object_class;
  object.mesh = &mesh;
  object.box = mesh.box;
  object.box.center = Eigen::Vector3d(x, y, ground_z_ + mesh.box.height / 2);
  object.box.yaw = yaw;
  Eigen::Affine3d pose =
      Eigen::Translation3d(object.box.center) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  object.label = rays_->add(mesh.mesh.transformed(pose), 0.6f);
  objects_.push_back(object);
  return objects_.back();
}

void StreetScene::addPole(double x, double y, double radius, double height) {
  if (committed_)
    throw std::logic_error("StreetScene: add after the scene was built");
  rays_->add(
      boxMesh({x - radius, y - radius, ground_z_}, {x + radius, y + radius, ground_z_ + height}),
      0.4f);
}

void StreetScene::addWall(double x, double y, double yaw, double length, double height,
                          double thickness) {
  if (committed_)
    throw std::logic_error("StreetScene: add after the scene was built");
  const TriangleMesh wall =
      boxMesh({-length / 2, -thickness / 2, 0}, {length / 2, thickness / 2, height});
  Eigen::Affine3d pose =
      Eigen::Translation3d(x, y, ground_z_) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  rays_->add(wall.transformed(pose), 0.3f);
}

void StreetScene::addHedge(double x, double y, double yaw, double length, double height,
                           double depth, std::uint64_t seed) {
  if (committed_)
    throw std::logic_error("StreetScene: add after the scene was built");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> vary(0.85, 1.0);
  const int sections = std::max(1, static_cast<int>(std::round(length / 0.4)));
  const double step = length / sections;
  const Eigen::Affine3d pose =
      Eigen::Translation3d(x, y, ground_z_) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  for (int s = 0; s < sections; ++s) {
    const double begin = -length / 2 + s * step, half_depth = depth * vary(rng) / 2;
    rays_->add(boxMesh({begin, -half_depth, 0}, {begin + step, half_depth, height * vary(rng)})
                   .transformed(pose),
               0.2f);
  }
}

void StreetScene::addPedestrian(double x, double y, double yaw, double height) {
  if (committed_)
    throw std::logic_error("StreetScene: add after the scene was built");
  const Eigen::Affine3d pose =
      Eigen::Translation3d(x, y, ground_z_) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  const double hip = 0.47 * height;
  for (double side : {-0.1, 0.1})
    rays_->add(boxMesh({-0.075, side - 0.075, 0}, {0.075, side + 0.075, hip}).transformed(pose),
               0.3f);
  rays_->add(boxMesh({-0.15, -0.225, hip}, {0.15, 0.225, height}).transformed(pose), 0.3f);
}

bool StreetScene::collides(const LibraryMesh& mesh, double x, double y, double clearance) const {
  const double r = 0.5 * std::hypot(mesh.box.length, mesh.box.width);
  for (const auto& o : objects_) {
    const double ro = 0.5 * std::hypot(o.box.length, o.box.width);
    if (std::hypot(o.box.center.x() - x, o.box.center.y() - y) < r + ro + clearance)
      return true;
  }
  return false;
}

std::unique_ptr<StreetScene> StreetScene::random(const std::vector<const LibraryMesh*>& meshes,
                                                 const SceneConfig& config, double mount_height,
                                                 std::uint64_t seed) {
  config.validate();
  if (meshes.empty())
    throw std::invalid_argument("scene: no meshes to place");
  auto scene = std::make_unique<StreetScene>(mount_height);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::size_t cars =
      config.min_cars + static_cast<std::size_t>(
                            unit(rng) * static_cast<double>(config.max_cars - config.min_cars + 1));
  int track = 0;
  for (std::size_t c = 0; c < std::min(cars, config.max_cars); ++c) {
    const LibraryMesh& mesh =
        *meshes[static_cast<std::size_t>(unit(rng) * static_cast<double>(meshes.size())) %
                meshes.size()];
    for (int attempt = 0; attempt < 50; ++attempt) {
      // Uniform in area between the two radii.
      const double r2min = config.min_distance * config.min_distance,
                   r2max = config.max_distance * config.max_distance;
      const double radius = std::sqrt(r2min + unit(rng) * (r2max - r2min));
      const double azimuth = 2 * M_PI * unit(rng);
      const double x = radius * std::cos(azimuth), y = radius * std::sin(azimuth);
      if (scene->collides(mesh, x, y, config.clearance))
        continue;
      scene->addCar(mesh, x, y, 2 * M_PI * unit(rng) - M_PI, track++);
      break;
    }
  }
  for (std::size_t p = 0; p < config.poles; ++p) {
    const double radius = 3 + unit(rng) * 30, azimuth = 2 * M_PI * unit(rng);
    const double x = radius * std::cos(azimuth), y = radius * std::sin(azimuth);
    bool inside = false;
    for (const auto& o : scene->objects())
      inside = inside || o.box.contains({x, y, o.box.center.z()}, 0.3);
    if (!inside)
      scene->addPole(x, y);
  }
  for (std::size_t w = 0; w < config.walls; ++w) {
    const double radius = config.max_distance + 5 + unit(rng) * 15, azimuth = 2 * M_PI * unit(rng);
    scene->addWall(radius * std::cos(azimuth), radius * std::sin(azimuth), azimuth + M_PI / 2,
                   10 + 20 * unit(rng));
  }
  return scene;
}

const RayScene& StreetScene::rays() {
  if (!committed_) {
    rays_->commit();
    committed_ = true;
  }
  return *rays_;
}

std::vector<ObjectObservation> observe(const Sweep& sweep,
                                       const std::vector<SceneObject>& objects) {
  std::vector<ObjectObservation> out;
  out.reserve(objects.size());
  for (const auto& object : objects) {
    ObjectObservation o;
    o.object = &object;
    o.corners = object.box.corners();
    o.distance = std::hypot(object.box.center.x(), object.box.center.y());
    const CanonicalFrame frame = CanonicalFrame::fromCorners(o.corners);
    for (std::size_t i = 0; i < sweep.points.size(); ++i) {
      if (!object.box.contains(sweep.points[i]))
        continue;
      o.partial_sensor.push_back(sweep.points[i]);
      o.partial_canonical.push_back(frame.toCanonical(sweep.points[i]));
      o.intensity.push_back(sweep.intensity[i]);
      o.hits_on_object += sweep.label[i] == object.label;
    }
    out.push_back(std::move(o));
  }
  return out;
}

PointCloud completeCanonical(const LibraryMesh& mesh, std::size_t count, std::uint64_t seed,
                             CompleteSurface surface) {
  const PointCloud object_frame = surface == CompleteSurface::kVisible
                                      ? sampleVisibleSurface(mesh.mesh, count, seed)
                                      : sampleSurface(mesh.mesh, count, seed);
  const CanonicalFrame frame = CanonicalFrame::fromBox(mesh.box);
  return frame.toCanonical(object_frame);
}

PointCloud completeInSensorFrame(const SceneObject& object, std::size_t count, std::uint64_t seed) {
  return CanonicalFrame::fromBox(object.box)
      .fromCanonical(completeCanonical(*object.mesh, count, seed));
}

}  // namespace lidar_completion

#include "lidar_completion/sim/visible_surface.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_completion/core/hashing.h"
#include "lidar_completion/sim/lidar.h"

namespace lidar_completion {
namespace {

/// Rays start this far beyond the point (metres): outside any car.
constexpr double kRayStart = 30.0;
/// Batches of surface samples drawn before giving up on a mesh that shows almost nothing.
constexpr std::size_t kMaxBatches = 64;

std::vector<Eigen::Vector3d> viewingDirections(const VisibleSurfaceConfig& config) {
  const double min_z = std::sin(config.min_elevation_deg * M_PI / 180.0);
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> directions;
  const auto n = static_cast<double>(config.directions);
  for (std::size_t k = 0; k < config.directions; ++k) {
    const double z = 1.0 - 2.0 * (static_cast<double>(k) + 0.5) / n;
    if (z < min_z)
      continue;
    const double r = std::sqrt(1.0 - z * z), phi = static_cast<double>(k) * golden_angle;
    directions.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return directions;
}

class VisibilityTest {
 public:
  VisibilityTest(const TriangleMesh& mesh, const VisibleSurfaceConfig& config)
      : directions_(viewingDirections(config)), tolerance_(config.tolerance) {
    scene_.add(mesh, 0.5f);
    scene_.commit();
  }
  bool visible(const Eigen::Vector3d& p) const {
    for (const Eigen::Vector3d& d : directions_) {
      const RayScene::Hit hit = scene_.cast(p + kRayStart * d, -d, kRayStart + 1.0);
      if (hit.hit && hit.distance > kRayStart - tolerance_)
        return true;
    }
    return false;
  }

 private:
  RayScene scene_;
  std::vector<Eigen::Vector3d> directions_;
  double tolerance_;
};

std::uint64_t batchSeed(std::uint64_t seed, std::size_t batch) {
  return splitmix64Mix(seed + 0x9e3779b97f4a7c15ULL * (batch + 1));
}

}  // namespace

CompleteSurface parseCompleteSurface(const std::string& value, const std::string& key) {
  if (value == "mesh")
    return CompleteSurface::kMesh;
  if (value == "visible")
    return CompleteSurface::kVisible;
  throw std::invalid_argument(key + " must be mesh or visible, got '" + value + "'");
}

void VisibleSurfaceConfig::validate() const {
  if (directions < 8 || directions > 100000)
    throw std::invalid_argument("visible_surface directions must be in [8, 100000], got " +
                                std::to_string(directions));
  if (!std::isfinite(min_elevation_deg) || min_elevation_deg < -90 || min_elevation_deg > 80)
    throw std::invalid_argument("visible_surface min_elevation_deg must be in [-90, 80], got " +
                                std::to_string(min_elevation_deg));
  if (!std::isfinite(tolerance) || tolerance <= 0 || tolerance > 0.1)
    throw std::invalid_argument("visible_surface tolerance must be in (0, 0.1] m, got " +
                                std::to_string(tolerance));
}

PointCloud sampleVisibleSurface(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed,
                                const VisibleSurfaceConfig& config) {
  config.validate();
  const VisibilityTest test(mesh, config);
  PointCloud out;
  out.reserve(count);
  for (std::size_t batch = 0; out.size() < count; ++batch) {
    if (batch == kMaxBatches)
      throw InvalidInput("visible surface: fewer than " + std::to_string(count) + " of " +
                         std::to_string(kMaxBatches * count) +
                         " surface samples are visible from outside");
    for (const Eigen::Vector3d& p : sampleSurface(mesh, count, batchSeed(seed, batch))) {
      if (out.size() < count && test.visible(p))
        out.push_back(p);
    }
  }
  return out;
}

double hiddenSurfaceShare(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed,
                          const VisibleSurfaceConfig& config) {
  config.validate();
  const VisibilityTest test(mesh, config);
  std::size_t hidden = 0;
  for (const Eigen::Vector3d& p : sampleSurface(mesh, count, seed))
    hidden += !test.visible(p);
  return count > 0 ? static_cast<double>(hidden) / static_cast<double>(count) : 0.0;
}

}  // namespace lidar_completion

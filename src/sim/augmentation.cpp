#include "lidar_completion/sim/augmentation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace lidar_completion {
namespace {

void requireRange(const char* key, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) {
    throw std::invalid_argument("augmentation: " + std::string(key) + " must be in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                                std::to_string(value));
  }
}

void requireOrdered(const char* lo_key, double lo, const char* hi_key, double hi) {
  if (!(lo > 0 && hi >= lo && std::isfinite(hi))) {
    throw std::invalid_argument("augmentation: need 0 < " + std::string(lo_key) + " <= " + hi_key +
                                ", got " + std::to_string(lo) + " and " + std::to_string(hi));
  }
}

/// 0 below the belt line (t = 0.5), 1 at the top, smooth in between.
double upperWeight(double t) {
  const double s = std::clamp((t - 0.5) / 0.5, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

std::uint64_t mixSeed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = (a + 0x9E3779B97F4A7C15ull) ^ (b * 0xBF58476D1CE4E5B9ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

void ShapeAugmentationConfig::validate() const {
  requireOrdered("min_length", min_length, "max_length", max_length);
  requireOrdered("min_width", min_width, "max_width", max_width);
  requireOrdered("min_height", min_height, "max_height", max_height);
  requireRange("max_scale_change", max_scale_change, 0.0, 0.5);
  requireRange("max_overhang", max_overhang, 0.0, 0.25);
  requireRange("max_cabin_shift", max_cabin_shift, 0.0, 0.15);
  requireRange("max_roof_change", max_roof_change, 0.0, 0.15);
  requireRange("max_taper", max_taper, 0.0, 0.2);
  if (variants_per_mesh > 999) {
    throw std::invalid_argument("augmentation: variants_per_mesh must be <= 999, got " +
                                std::to_string(variants_per_mesh));
  }
}

ShapeDeformation drawDeformation(const ShapeAugmentationConfig& config,
                                 const Eigen::Vector3d& extent, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> sym(-1.0, 1.0);
  ShapeDeformation d;
  d.overhang = config.max_overhang * sym(rng);
  d.cabin_shift = config.max_cabin_shift * sym(rng);
  d.roof = config.max_roof_change * sym(rng);
  d.taper = config.max_taper * sym(rng);
  auto size = [&](double source, double lo, double hi) {
    const double drawn = source * (1 + config.max_scale_change * sym(rng));
    return std::clamp(drawn, std::min(lo, source), std::max(hi, source));
  };
  d.length = size(extent.x(), config.min_length, config.max_length);
  d.width = size(extent.y(), config.min_width, config.max_width);
  d.height = size(extent.z(), config.min_height, config.max_height);
  return d;
}

TriangleMesh deformMesh(const TriangleMesh& mesh, const ShapeDeformation& d) {
  const AxisAlignedBox before = mesh.bounds();
  const Eigen::Vector3d extent = before.extent(), center = before.center();
  if (!(extent.minCoeff() > 0))
    throw InvalidInput("deformMesh: the mesh is flat");
  TriangleMesh out = mesh;
  for (auto& vertex : out.vertices) {
    const Eigen::Vector3d p = vertex.cast<double>() - center;
    const double u = std::clamp(2 * p.x() / extent.x(), -1.0, 1.0);
    const double t = std::clamp(p.z() / extent.z() + 0.5, 0.0, 1.0);
    const double upper = upperWeight(t);
    Eigen::Vector3d q;
    q.x() = 0.5 * extent.x() * (u + d.overhang * (u * u * u - u) + d.cabin_shift * (1 - u * u));
    q.y() = p.y() * (1 - d.taper * upper);
    q.z() = p.z() + d.roof * extent.z() * upper * (1 - u * u);
    vertex = q.cast<float>();
  }
  // Scale to the drawn extents and re-centre on the new bounding box.
  const AxisAlignedBox warped = out.bounds();
  const Eigen::Vector3d scale(d.length / warped.extent().x(), d.width / warped.extent().y(),
                              d.height / warped.extent().z());
  const Eigen::Vector3d mid = warped.center();
  for (auto& vertex : out.vertices) {
    vertex = ((vertex.cast<double>() - mid).cwiseProduct(scale)).cast<float>();
  }
  return out;
}

LibraryMesh makeVariant(const LibraryMesh& source, const ShapeAugmentationConfig& config,
                        std::size_t variant, std::uint64_t seed) {
  if (variant < 1)
    throw std::invalid_argument("makeVariant: variant numbers start at 1");
  std::uint64_t id_hash = 1469598103934665603ull;
  for (unsigned char c : source.entry.id)
    id_hash = (id_hash ^ c) * 1099511628211ull;
  const ShapeDeformation d = drawDeformation(config, source.mesh.bounds().extent(),
                                             mixSeed(mixSeed(seed, id_hash), variant));
  LibraryMesh out = source;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "~a%02zu", variant);
  out.entry.id = source.entry.id + suffix;
  out.mesh = deformMesh(source.mesh, d);
  const Eigen::Vector3d extent = out.mesh.bounds().extent();
  out.box.length = extent.x();
  out.box.width = extent.y();
  out.box.height = extent.z();
  out.geometry_hash = out.mesh.geometryHash();
  return out;
}

std::string sourceMeshId(const std::string& id) {
  return id.substr(0, id.find('~'));
}

}  // namespace lidar_completion

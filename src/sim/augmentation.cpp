#include "lidar_completion/sim/augmentation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "lidar_completion/core/hashing.h"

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
  return splitmix64Mix((a + 0x9E3779B97F4A7C15ull) ^ (b * 0xBF58476D1CE4E5B9ull));
}

/// `mesh` moved and scaled per axis so that its bounding box becomes `target`.
TriangleMesh fitToBox(const TriangleMesh& mesh, const AxisAlignedBox& target) {
  const AxisAlignedBox box = mesh.bounds();
  if (!(box.extent().minCoeff() > 0))
    throw InvalidInput("spliceMeshes: a mesh is flat");
  const Eigen::Vector3d scale = target.extent().cwiseQuotient(box.extent());
  TriangleMesh out = mesh;
  for (auto& v : out.vertices)
    v = ((v.cast<double>() - box.center()).cwiseProduct(scale) + target.center()).cast<float>();
  return out;
}

/// The part of `mesh` where side * (x - cut) >= 0; a triangle across the plane is clipped at it
/// (one edge pass of Sutherland-Hodgman) and its remaining polygon fanned into triangles.
TriangleMesh clipAlongLength(const TriangleMesh& mesh, double cut, double side) {
  TriangleMesh out;
  out.vertices = mesh.vertices;  // unused ones are ignored by bounds, sampling and ray casting
  for (const auto& t : mesh.triangles) {
    std::array<std::uint32_t, 4> polygon{};
    std::size_t n = 0;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      const double da = side * (mesh.vertices[a].x() - cut);
      const double db = side * (mesh.vertices[b].x() - cut);
      if (da >= 0)
        polygon[n++] = a;
      if ((da >= 0) != (db >= 0)) {
        const float f = static_cast<float>(da / (da - db));
        out.vertices.push_back(mesh.vertices[a] + f * (mesh.vertices[b] - mesh.vertices[a]));
        polygon[n++] = static_cast<std::uint32_t>(out.vertices.size() - 1);
      }
    }
    for (std::size_t k = 1; k + 1 < n; ++k)
      out.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  return out;
}

/// Height above `floor_z` and half width about `mid_y` of the section of `mesh` at x = cut (the
/// points where triangle edges cross the plane); zero when nothing crosses it.
Eigen::Vector2d sectionSize(const TriangleMesh& mesh, double cut, double floor_z, double mid_y) {
  Eigen::Vector2d size(0, 0);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = mesh.vertices[t[k]].cast<double>();
      const Eigen::Vector3d b = mesh.vertices[t[(k + 1) % 3]].cast<double>();
      if ((a.x() >= cut) == (b.x() >= cut))
        continue;
      const Eigen::Vector3d p = a + (cut - a.x()) / (b.x() - a.x()) * (b - a);
      size = size.cwiseMax(Eigen::Vector2d(p.z() - floor_z, std::abs(p.y() - mid_y)));
    }
  }
  return size;
}

/// The height and width ratios of `front`'s section at the cut to `rear`'s, clamped to
/// [1/kMaxSectionRatio, kMaxSectionRatio] so that very different sections (a pickup's bed against
/// a van's roof) keep a smaller step instead of a gross distortion; 1 where a section is empty.
Eigen::Vector2d sectionRatio(const TriangleMesh& front, const TriangleMesh& rear, double cut,
                             const AxisAlignedBox& box) {
  constexpr double kMaxSectionRatio = 1.5;
  const Eigen::Vector2d f = sectionSize(front, cut, box.min.z(), box.center().y());
  const Eigen::Vector2d r = sectionSize(rear, cut, box.min.z(), box.center().y());
  if (!(f.minCoeff() > 0 && r.minCoeff() > 0))
    return Eigen::Vector2d(1, 1);
  return f.cwiseQuotient(r).cwiseMax(1 / kMaxSectionRatio).cwiseMin(kMaxSectionRatio);
}

/// The rear part's height (above the floor) and width scaled by `ratio` at the cut, the scale
/// fading smoothly to 1 at the rear end: the roof line and the sides meet the front's at the
/// seam instead of stepping. Applied after clipping, so that the seam's vertices get exactly
/// `ratio`.
TriangleMesh scaleTowardsCut(TriangleMesh rear, const Eigen::Vector2d& ratio, double cut,
                             const AxisAlignedBox& box) {
  const double floor_z = box.min.z(), mid_y = box.center().y(), span = cut - box.min.x();
  for (auto& v : rear.vertices) {
    const double s = std::clamp((v.x() - box.min.x()) / span, 0.0, 1.0);
    const double w = s * s * (3 - 2 * s);  // 1 at the cut, 0 at the rear end
    v.z() = static_cast<float>(floor_z + (v.z() - floor_z) * (1 + (ratio.x() - 1) * w));
    v.y() = static_cast<float>(mid_y + (v.y() - mid_y) * (1 + (ratio.y() - 1) * w));
  }
  return rear;
}

/// The partner and cut of a spliced variant, or nullptr when this variant is not spliced.
const LibraryMesh* drawSplice(const LibraryMesh& source, const ShapeAugmentationConfig& config,
                              const std::vector<const LibraryMesh*>& partners, std::uint64_t seed,
                              double& cut_u, bool& source_is_front) {
  std::vector<const LibraryMesh*> others;
  for (const LibraryMesh* p : partners)
    if (p->entry.id != source.entry.id)
      others.push_back(p);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (others.empty() || !(unit(rng) < config.splice_probability))
    return nullptr;
  const LibraryMesh* partner = others[rng() % others.size()];
  cut_u = config.max_splice_offset * (2 * unit(rng) - 1);
  source_is_front = unit(rng) < 0.5;
  return partner;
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
  requireRange("splice_probability", splice_probability, 0.0, 1.0);
  requireRange("max_splice_offset", max_splice_offset, 0.0, 0.5);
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

TriangleMesh spliceMeshes(const TriangleMesh& front, const TriangleMesh& rear, double cut_u) {
  if (!(std::abs(cut_u) < 1))
    throw InvalidInput("spliceMeshes: the cut must lie inside the box (|cut_u| < 1), got " +
                       std::to_string(cut_u));
  const AxisAlignedBox box = front.bounds();
  if (!(box.extent().minCoeff() > 0))
    throw InvalidInput("spliceMeshes: a mesh is flat");
  const double cut = box.center().x() + 0.5 * cut_u * box.extent().x();
  const TriangleMesh fitted = fitToBox(rear, box);
  const Eigen::Vector2d ratio = sectionRatio(front, fitted, cut, box);
  TriangleMesh out = clipAlongLength(front, cut, +1);
  out.append(scaleTowardsCut(clipAlongLength(fitted, cut, -1), ratio, cut, box));
  return out;
}

LibraryMesh makeVariant(const LibraryMesh& source, const ShapeAugmentationConfig& config,
                        std::size_t variant, std::uint64_t seed,
                        const std::vector<const LibraryMesh*>& partners) {
  if (variant < 1)
    throw std::invalid_argument("makeVariant: variant numbers start at 1");
  const std::uint64_t variant_seed = mixSeed(mixSeed(seed, fnv1a(source.entry.id)), variant);
  LibraryMesh out = source;
  double cut_u = 0;
  bool source_is_front = true;
  // Its own stream, so that variants without splicing are the same as before splicing existed.
  if (const LibraryMesh* partner = drawSplice(
          source, config, partners, mixSeed(variant_seed, 0x5ed1ceull), cut_u, source_is_front)) {
    out.mesh = source_is_front ? spliceMeshes(source.mesh, partner->mesh, cut_u)
                               : spliceMeshes(fitToBox(partner->mesh, source.mesh.bounds()),
                                              source.mesh, cut_u);
    out.splice_partner = partner->entry.id;
  }
  const ShapeDeformation d = drawDeformation(config, out.mesh.bounds().extent(), variant_seed);
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "~a%02zu", variant);
  out.entry.id = source.entry.id + suffix;
  out.mesh = deformMesh(out.mesh, d);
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

#pragma once
/// Triangle meshes: loading (assimp: AC3D .ac/.acc, OBJ, PLY, STL, glTF, ...; Quake II MD2 and
/// Trigger Rally's .vehicle files, a body with its wheels placed, read here), transforms and
/// area-weighted surface sampling.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

/// A mesh that cannot be read; the message names the file.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  /// Total surface area (units of the vertices, squared).
  double area() const;
  /// Axis-aligned bounds of the vertices used by triangles. Throws InvalidInput when empty.
  AxisAlignedBox bounds() const;
  /// A copy with every vertex mapped by `transform`.
  TriangleMesh transformed(const Eigen::Affine3d& transform) const;
  /// Appends `other`'s triangles (vertex indices shifted).
  void append(const TriangleMesh& other);
  /// A hash of the geometry that ignores materials and vertex order: colour variants of the
  /// same model hash equal. Coordinates are quantised to `resolution`.
  std::uint64_t geometryHash(double resolution = 1e-3) const;
};

/// Loads every mesh of a file into one triangle soup (node transforms applied). Throws MeshError
/// naming the file when it is missing, unreadable or has no triangles.
TriangleMesh loadMesh(const std::string& path);

/// `count` points uniformly distributed over the surface (by area), reproducible for a seed.
/// Throws InvalidInput when the mesh has no area.
PointCloud sampleSurface(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed);

/// An axis-aligned box as 12 triangles (for scenes and tests).
TriangleMesh boxMesh(const Eigen::Vector3d& min, const Eigen::Vector3d& max);

}  // namespace lidar_completion

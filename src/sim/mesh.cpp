#include "lidar_completion/sim/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <random>

#include "lidar_completion/core/hashing.h"

namespace lidar_completion {

double TriangleMesh::area() const {
  double total = 0;
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = vertices[t[0]].cast<double>(), b = vertices[t[1]].cast<double>(),
                          c = vertices[t[2]].cast<double>();
    total += 0.5 * (b - a).cross(c - a).norm();
  }
  return total;
}

AxisAlignedBox TriangleMesh::bounds() const {
  if (triangles.empty())
    throw InvalidInput("bounds of a mesh without triangles");
  AxisAlignedBox box{vertices[triangles[0][0]].cast<double>(),
                     vertices[triangles[0][0]].cast<double>()};
  for (const auto& t : triangles) {
    for (auto i : t) {
      box.min = box.min.cwiseMin(vertices[i].cast<double>());
      box.max = box.max.cwiseMax(vertices[i].cast<double>());
    }
  }
  return box;
}

TriangleMesh TriangleMesh::transformed(const Eigen::Affine3d& transform) const {
  TriangleMesh out = *this;
  for (auto& v : out.vertices)
    v = (transform * v.cast<double>()).cast<float>();
  return out;
}

void TriangleMesh::append(const TriangleMesh& other) {
  const auto offset = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles)
    triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
}

std::uint64_t TriangleMesh::geometryHash(double resolution) const {
  // Hash the multiset of quantised triangle centroids: independent of vertex order and materials.
  std::vector<std::uint64_t> keys;
  keys.reserve(triangles.size());
  for (const auto& t : triangles) {
    const Eigen::Vector3d c = (vertices[t[0]].cast<double>() + vertices[t[1]].cast<double>() +
                               vertices[t[2]].cast<double>()) /
                              3;
    std::uint64_t h = kFnv1aOffset;
    for (int k = 0; k < 3; ++k) {
      const auto q = static_cast<std::int64_t>(std::llround(c[k] / resolution));
      h = fnv1aStep(h, static_cast<std::uint64_t>(q));
    }
    keys.push_back(h);
  }
  std::sort(keys.begin(), keys.end());
  std::uint64_t h = kFnv1aOffset ^ keys.size();
  for (auto k : keys)
    h = fnv1aStep(h, k);
  return h;
}

TriangleMesh loadMesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw MeshError(path + ": no such mesh file");
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_PreTransformVertices |
                                  aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) {
    throw MeshError(path + ": cannot read mesh (" + importer.GetErrorString() + ")");
  }
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const auto offset = static_cast<std::uint32_t>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      mesh.vertices.emplace_back(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3)
        continue;  // points and lines
      mesh.triangles.push_back(
          {offset + face.mIndices[0], offset + face.mIndices[1], offset + face.mIndices[2]});
    }
  }
  if (mesh.triangles.empty())
    throw MeshError(path + ": the file holds no triangles");
  return mesh;
}

PointCloud sampleSurface(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(),
                          b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(total);
  }
  if (!(total > 0))
    throw InvalidInput("surface sampling: the mesh has no area");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointCloud points;
  points.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double r = u(rng) * total;
    const std::size_t k = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), r) -
                                 cumulative.begin()),
        cumulative.size() - 1);
    const auto& t = mesh.triangles[k];
    double s = u(rng), w = u(rng);
    if (s + w > 1) {
      s = 1 - s;
      w = 1 - w;
    }
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(),
                          b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    points.push_back(a + s * (b - a) + w * (c - a));
  }
  return points;
}

TriangleMesh boxMesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back(static_cast<float>(i & 1 ? hi.x() : lo.x()),
                            static_cast<float>(i & 2 ? hi.y() : lo.y()),
                            static_cast<float>(i & 4 ? hi.z() : lo.z()));
  }
  // Two triangles per face, wound outwards.
  const std::uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

}  // namespace lidar_completion

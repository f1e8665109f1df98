#include "lidar_completion/sim/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <sstream>

#include <tinyxml2.h>

#include "lidar_completion/core/hashing.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/core/parse_number.h"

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

namespace {

/// Quake II's MD2 (UFO:AI's vehicles), first frame. Read here because assimp 5.2 rejects a file
/// whose frames end it (its header check uses >= on the last block; UFO:AI's files carry no
/// OpenGL commands after the frames).
TriangleMesh readMd2(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  constexpr std::size_t kHeaderBytes = 68, kTriangleBytes = 12, kFrameHeaderBytes = 40;
  auto fail = [&](const std::string& why) {
    return MeshError(path + ": bad MD2 file (" + why + ")");
  };
  if (bytes.size() < kHeaderBytes || bytes.compare(0, 4, "IDP2") != 0)
    throw fail("no IDP2 header");
  std::int32_t h[16];
  std::memcpy(h, bytes.data() + 4, sizeof(h));
  const std::int64_t vertex_count = h[5], triangle_count = h[7], frame_count = h[9];
  const std::int64_t triangles_at = h[12], frames_at = h[13];
  auto fits = [&](std::int64_t at, std::int64_t size) {
    return at >= 0 && size >= 0 && at + size <= static_cast<std::int64_t>(bytes.size());
  };
  if (h[0] != 8 || vertex_count <= 0 || triangle_count <= 0 || frame_count <= 0 ||
      !fits(triangles_at, triangle_count * kTriangleBytes) ||
      !fits(frames_at, kFrameHeaderBytes + 4 * vertex_count))
    throw fail("version, counts or offsets out of the file");
  float scale_translate[6];
  std::memcpy(scale_translate, bytes.data() + frames_at, sizeof(scale_translate));
  TriangleMesh mesh;
  const auto* packed =
      reinterpret_cast<const unsigned char*>(bytes.data() + frames_at + kFrameHeaderBytes);
  for (std::int64_t v = 0; v < vertex_count; ++v) {
    Eigen::Vector3f p;
    for (int k = 0; k < 3; ++k)
      p[k] = packed[4 * v + k] * scale_translate[k] + scale_translate[3 + k];
    mesh.vertices.push_back(p);
  }
  for (std::int64_t t = 0; t < triangle_count; ++t) {
    std::uint16_t index[3];
    std::memcpy(index, bytes.data() + triangles_at + t * kTriangleBytes, sizeof(index));
    if (index[0] >= vertex_count || index[1] >= vertex_count || index[2] >= vertex_count)
      throw fail("triangle " + std::to_string(t) + " names a vertex past " +
                 std::to_string(vertex_count));
    mesh.triangles.push_back({index[0], index[1], index[2]});
  }
  return mesh;
}

TriangleMesh readWithAssimp(const std::string& path) {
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

/// "x, y, z" (Trigger Rally's positions): three finite numbers, else nullopt.
std::optional<Eigen::Vector3d> parseTriple(const std::string& text) {
  std::vector<double> values;
  std::stringstream fields(text);
  for (std::string field; std::getline(fields, field, ',');) {
    const std::size_t begin = field.find_first_not_of(" \t\n"),
                      end = field.find_last_not_of(" \t\n");
    const auto v = begin == std::string::npos
                       ? std::nullopt
                       : parseWholeNumber(field.substr(begin, end - begin + 1));
    if (!v || !std::isfinite(*v))
      return std::nullopt;
    values.push_back(*v);
  }
  if (values.size() != 3)
    return std::nullopt;
  return Eigen::Vector3d(values[0], values[1], values[2]);
}

/// Trigger Rally's vehicle description (.vehicle, XML): the body model of each `<part>`
/// scaled by its `scale`, and `genparams`' wheel model placed at every `<wheel pos>` of that
/// part, scaled to the wheel's `radius` (the physics radius, the model's half height). Read
/// here because the body files hold no wheels; the frame is the part's (x right, y forward,
/// z up, metres).
TriangleMesh readTriggerRallyVehicle(const std::string& path) {
  auto fail = [&](const std::string& why) {
    return MeshError(path + ": bad Trigger Rally vehicle file (" + why + ")");
  };
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    throw fail(std::string("not XML: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* vehicle = doc.FirstChildElement("vehicle");
  if (!vehicle)
    throw fail("no <vehicle>");
  auto number = [&](const tinyxml2::XMLElement* e, const char* name) {
    const char* text = e->Attribute(name);
    const auto v = text ? parseWholeNumber(text) : std::nullopt;
    if (!v || !std::isfinite(*v))
      throw fail("<" + std::string(e->Name()) + "> needs a number " + name + ", got '" +
                 (text ? text : "") + "'");
    return *v;
  };
  auto position = [&](const tinyxml2::XMLElement* e) {
    const std::string text = e->Attribute("pos") ? e->Attribute("pos") : "";
    const std::optional<Eigen::Vector3d> p = parseTriple(text);
    if (!p)
      throw fail("a wheel's pos must be three numbers, got '" + text + "'");
    return *p;
  };
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  const tinyxml2::XMLElement* genparams = vehicle->FirstChildElement("genparams");
  if (!genparams || !genparams->Attribute("wheelmodel"))
    throw fail("no <genparams wheelmodel>");
  const TriangleMesh wheel = loadMesh((folder / genparams->Attribute("wheelmodel")).string());
  const AxisAlignedBox wheel_bounds = wheel.bounds();
  const double wheel_half_height =
      0.5 * std::max(wheel_bounds.extent().y(), wheel_bounds.extent().z());
  TriangleMesh car;
  for (auto* part = vehicle->FirstChildElement("part"); part;
       part = part->NextSiblingElement("part")) {
    if (!part->Attribute("model"))
      continue;
    const double scale = number(part, "scale");
    car.append(loadMesh((folder / part->Attribute("model")).string())
                   .transformed(Eigen::Affine3d(Eigen::Scaling(scale))));
    for (auto* w = part->FirstChildElement("wheel"); w; w = w->NextSiblingElement("wheel")) {
      const double radius = number(w, "radius");
      if (!(radius > 0) || !(wheel_half_height > 0))
        throw fail("a wheel needs a radius > 0 and a wheel model with a height");
      const Eigen::Affine3d place = Eigen::Translation3d(position(w)) *
                                    Eigen::Scaling(radius / wheel_half_height) *
                                    Eigen::Translation3d(-wheel_bounds.center());
      car.append(wheel.transformed(place));
    }
  }
  if (car.triangles.empty())
    throw fail("no <part> names a model");
  return car;
}

}  // namespace

TriangleMesh loadMesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw MeshError(path + ": no such mesh file");
  const std::string extension = lowerExtension(path);
  if (extension == ".md2")
    return readMd2(path);
  if (extension == ".vehicle")
    return readTriggerRallyVehicle(path);
  return readWithAssimp(path);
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

#include "lidar_completion/sim/mesh_library.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <stdexcept>

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void run(const std::string& command, const std::string& what) {
  if (std::system(command.c_str()) != 0)
    throw std::runtime_error(what + " failed: " + command);
}

bool allExist(const fs::path& folder, const std::vector<std::string>& files) {
  return std::all_of(files.begin(), files.end(),
                     [&](const std::string& f) { return fs::exists(folder / f); });
}

/// The folder that holds `root/file` for a source: the installed package, or the cache.
fs::path packageRoot(const MeshSource& s, const std::string& cache,
                     const std::vector<std::string>& files, bool allow_download,
                     std::ostream* log) {
  const fs::path installed = fs::path("/") / s.root;
  if (allExist(installed, files))
    return installed;
  const fs::path extracted = fs::path(cache) / "meshes" / s.name;
  if (allExist(extracted / s.root, files))
    return extracted / s.root;
  if (!allow_download) {
    throw std::runtime_error("meshes of source '" + s.name + "' are missing: install " + s.package +
                             " or allow the download into " + cache);
  }
  const fs::path debs = fs::path(cache) / "debs";
  fs::create_directories(debs);
  fs::create_directories(extracted);
  std::string deb;
  auto findDeb = [&]() {
    for (const auto& e : fs::directory_iterator(debs)) {
      const std::string name = e.path().filename().string();
      if (name.rfind(s.package + "_", 0) == 0 && e.path().extension() == ".deb")
        deb = e.path().string();
    }
  };
  findDeb();
  if (deb.empty()) {
    if (log)
      *log << "[meshes] downloading Debian package " << s.package << " into " << debs.string()
           << "\n";
    run("cd " + shellQuote(debs.string()) + " && apt-get download -q " + shellQuote(s.package) +
            " >&2",
        "apt-get download " + s.package + " (run `apt-get update` first?)");
    findDeb();
    if (deb.empty())
      throw std::runtime_error("apt-get download " + s.package + " left no .deb");
  }
  if (log)
    *log << "[meshes] extracting " << files.size() << " meshes of " << s.package << "\n";
  std::string members;
  for (const auto& f : files)
    members += " " + shellQuote("./" + s.root + "/" + f);
  run("dpkg-deb --fsys-tarfile " + shellQuote(deb) + " | tar -x -C " +
          shellQuote(extracted.string()) + members,
      "extracting meshes from " + deb);
  return extracted / s.root;
}

/// The folder that holds the entries' files: the package's root, or for an archive source the
/// cache folder its members are unzipped into (each with its whole folder: materials, textures).
fs::path sourceRoot(const MeshSource& s, const std::string& cache,
                    const std::vector<std::string>& files, bool allow_download, std::ostream* log) {
  if (s.archive.empty())
    return packageRoot(s, cache, files, allow_download, log);
  const fs::path unzipped = fs::path(cache) / "meshes" / s.name / "unzipped";
  if (allExist(unzipped, files))
    return unzipped;
  const fs::path archive = packageRoot(s, cache, {s.archive}, allow_download, log) / s.archive;
  if (log)
    *log << "[meshes] unzipping " << files.size() << " meshes of " << s.archive << "\n";
  // One pattern per folder: unzip fails on a pattern that repeats (two meshes in one folder).
  std::set<std::string> patterns;
  for (const auto& f : files) {
    const std::string folder = fs::path(f).parent_path().string();
    patterns.insert(folder.empty() ? f : folder + "/*");
  }
  std::string members;
  for (const auto& p : patterns)
    members += " " + shellQuote(p);
  fs::create_directories(unzipped);
  run("unzip -o -q " + shellQuote(archive.string()) + members + " -d " +
          shellQuote(unzipped.string()),
      "unzipping meshes from " + archive.string() + " (is unzip installed?)");
  for (const auto& f : files) {
    if (!fs::exists(unzipped / f))
      throw MeshError(s.archive + " holds no member " + f);
  }
  return unzipped;
}

/// The mesh in the object frame, in metres: scaled to the entry's length when it names one.
TriangleMesh objectFrameMesh(const MeshEntry& e, const MeshSource& s, const fs::path& root) {
  const bool front_negative = e.front == 0 ? s.front_negative : e.front < 0;
  const std::string path = (root / e.file).string();
  TriangleMesh file_mesh = loadMesh(path);
  for (const auto& part : e.parts)
    file_mesh.append(loadMesh((root / part).string()));
  TriangleMesh mesh =
      toObjectFrame(file_mesh, s.up, e.length_m > 0 ? 1.0 : s.scale, front_negative);
  if (e.length_m > 0) {
    const double length = mesh.bounds().extent().x();
    if (!(length > 0))
      throw MeshError(path + ": the mesh has no length to scale to " + std::to_string(e.length_m));
    for (auto& v : mesh.vertices)
      v *= static_cast<float>(e.length_m / length);
  }
  return mesh;
}

Eigen::Vector3d axisVector(const std::string& up) {
  if (up.size() != 2 || (up[0] != '+' && up[0] != '-') || up[1] < 'x' || up[1] > 'z') {
    throw std::runtime_error("up axis must be one of +x -x +y -y +z -z, got '" + up + "'");
  }
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  v[up[1] - 'x'] = up[0] == '+' ? 1.0 : -1.0;
  return v;
}

std::string requireString(const YAML::Node& node, const char* key, const std::string& where) {
  if (!node[key] || !node[key].IsScalar() || node[key].as<std::string>().empty()) {
    throw std::runtime_error(where + ": missing '" + key + "'");
  }
  return node[key].as<std::string>();
}

/// +1 for "+length", -1 for "-length".
int parseFront(const YAML::Node& node, const std::string& where) {
  const std::string front = node.as<std::string>();
  if (front != "+length" && front != "-length")
    throw std::runtime_error(where + ": front must be +length or -length, got '" + front + "'");
  return front == "-length" ? -1 : 1;
}

}  // namespace

std::string MeshLibraryConfig::defaultCacheDir() {
  if (const char* env = std::getenv("LIDAR_COMPLETION_CACHE"))
    return env;
  if (const char* home = std::getenv("HOME"))
    return std::string(home) + "/.cache/lidar_completion";
  return "/tmp/lidar_completion_cache";
}

const std::vector<std::string>& splitNames() {
  static const std::vector<std::string> names{"train", "val", "test"};
  return names;
}

const std::vector<std::string>& objectClassNames() {
  static const std::vector<std::string> names{"car", "van", "pickup", "suv"};
  return names;
}

TriangleMesh toObjectFrame(const TriangleMesh& mesh, const std::string& up, double scale,
                           bool front_negative) {
  if (!(scale > 0))
    throw std::runtime_error("mesh scale must be > 0");
  const Eigen::Vector3d z = axisVector(up);
  // The two horizontal file axes, and their extents once up is fixed.
  const int up_index = static_cast<int>((up[1] - 'x'));
  const int a = (up_index + 1) % 3, b = (up_index + 2) % 3;
  const AxisAlignedBox bounds = mesh.bounds();
  const Eigen::Vector3d extent = bounds.extent();
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  // The longer horizontal extent is the length; the front (the box heading) goes to +x.
  x[extent[a] >= extent[b] ? a : b] = front_negative ? -1.0 : 1.0;
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d rotation;
  rotation.row(0) = x.transpose();
  rotation.row(1) = y.transpose();
  rotation.row(2) = z.transpose();
  Eigen::Affine3d transform = Eigen::Affine3d::Identity();
  transform.linear() = scale * rotation;
  TriangleMesh out = mesh.transformed(transform);
  const Eigen::Vector3d center = out.bounds().center();
  for (auto& v : out.vertices)
    v -= center.cast<float>();
  return out;
}

void MeshLibrary::readCatalogue(const std::string& path, std::vector<MeshSource>& sources,
                                std::vector<MeshEntry>& entries) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw MeshError(path + ": cannot read the mesh catalogue (" + e.what() + ")");
  }
  if (!root["sources"] || !root["sources"].IsMap())
    throw std::runtime_error(path + ": no 'sources' map");
  if (!root["meshes"] || !root["meshes"].IsSequence())
    throw std::runtime_error(path + ": no 'meshes' list");
  for (const auto& kv : root["sources"]) {
    MeshSource s;
    s.name = kv.first.as<std::string>();
    const std::string where = path + ": source " + s.name;
    s.package = requireString(kv.second, "package", where);
    s.licence = requireString(kv.second, "licence", where);
    s.root = requireString(kv.second, "root", where);
    if (kv.second["up"])
      s.up = kv.second["up"].as<std::string>();
    if (kv.second["scale"])
      s.scale = kv.second["scale"].as<double>();
    if (kv.second["front"])
      s.front_negative = parseFront(kv.second["front"], where) < 0;
    if (kv.second["archive"])
      s.archive = requireString(kv.second, "archive", where);
    if (kv.second["opt_in"]) {
      const YAML::Node opt_in = kv.second["opt_in"];
      if (!opt_in.IsScalar() ||
          (opt_in.as<std::string>() != "true" && opt_in.as<std::string>() != "false")) {
        throw std::runtime_error(where + ": opt_in must be true or false");
      }
      s.opt_in = opt_in.as<std::string>() == "true";
    }
    axisVector(s.up);
    sources.push_back(s);
  }
  std::set<std::string> ids;
  for (std::size_t i = 0; i < root["meshes"].size(); ++i) {
    const YAML::Node n = root["meshes"][i];
    const std::string where = path + ": mesh " + std::to_string(i + 1) +
                              (n["id"] ? " (" + n["id"].as<std::string>() + ")" : std::string());
    MeshEntry e{requireString(n, "id", where), requireString(n, "source", where),
                requireString(n, "file", where), requireString(n, "class", where),
                requireString(n, "split", where)};
    if (!ids.insert(e.id).second)
      throw std::runtime_error(where + ": duplicate id");
    if (n["length_m"]) {
      e.length_m = n["length_m"].as<double>(-1.0);  // not a number: out of range below
      if (!(e.length_m >= 1.0 && e.length_m <= 10.0))
        throw std::runtime_error(where + ": length_m must be in [1, 10] metres, got " +
                                 n["length_m"].as<std::string>());
    }
    if (n["front"])
      e.front = parseFront(n["front"], where);
    if (n["parts"]) {
      const YAML::Node parts = n["parts"];
      for (std::size_t k = 0; parts.IsSequence() && k < parts.size(); ++k) {
        if (!parts[k].IsScalar() || parts[k].as<std::string>().empty())
          break;
        e.parts.push_back(parts[k].as<std::string>());
      }
      if (!parts.IsSequence() || e.parts.size() != parts.size() || e.parts.empty())
        throw std::runtime_error(where + ": parts must be a non-empty list of files");
    }
    if (std::none_of(sources.begin(), sources.end(),
                     [&](const auto& s) { return s.name == e.source; })) {
      throw std::runtime_error(where + ": unknown source '" + e.source + "'");
    }
    const auto& splits = splitNames();
    if (std::find(splits.begin(), splits.end(), e.split) == splits.end()) {
      throw std::runtime_error(where + ": split must be train, val or test");
    }
    const auto& classes = objectClassNames();
    if (std::find(classes.begin(), classes.end(), e.object_class) == classes.end()) {
      throw std::runtime_error(where + ": class must be car, van, pickup or suv");
    }
    entries.push_back(e);
  }
}

MeshLibrary MeshLibrary::load(const MeshLibraryConfig& config, std::ostream* log) {
  std::vector<MeshSource> sources;
  std::vector<MeshEntry> entries;
  readCatalogue(config.catalogue, sources, entries);
  auto wanted = [](const std::vector<std::string>& list, const std::string& v) {
    return list.empty() || std::find(list.begin(), list.end(), v) != list.end();
  };
  const bool all_sources =
      std::find(config.sources.begin(), config.sources.end(), "all") != config.sources.end();
  auto wantedSource = [&](const MeshSource& s) {
    if (all_sources)
      return true;
    return config.sources.empty() ? !s.opt_in : wanted(config.sources, s.name);
  };
  for (const auto& name : config.sources) {
    if (name != "all" && std::none_of(sources.begin(), sources.end(),
                                      [&](const auto& s) { return s.name == name; })) {
      std::string valid;
      for (const auto& s : sources)
        valid += (valid.empty() ? "" : ", ") + s.name;
      throw MeshError("unknown mesh source '" + name + "' (valid: " + valid + ", all)");
    }
  }
  const std::string cache =
      config.cache_dir.empty() ? MeshLibraryConfig::defaultCacheDir() : config.cache_dir;
  MeshLibrary library;
  std::map<std::uint64_t, std::string> seen;
  for (const auto& source : sources) {
    if (!wantedSource(source))
      continue;
    std::vector<const MeshEntry*> members;
    std::vector<std::string> files;
    for (const auto& e : entries) {
      if (e.source == source.name && wanted(config.splits, e.split)) {
        members.push_back(&e);
        files.push_back(e.file);
        files.insert(files.end(), e.parts.begin(), e.parts.end());
      }
    }
    if (members.empty())
      continue;
    const fs::path root = sourceRoot(source, cache, files, config.allow_download, log);
    for (const MeshEntry* e : members) {
      LibraryMesh m;
      m.entry = *e;
      m.source = source;
      m.path = (root / e->file).string();
      m.mesh = objectFrameMesh(*e, source, root);
      const Eigen::Vector3d extent = m.mesh.bounds().extent();
      m.box.length = extent.x();
      m.box.width = extent.y();
      m.box.height = extent.z();
      m.geometry_hash = m.mesh.geometryHash();
      if (seen.count(m.geometry_hash)) {
        library.duplicates_.push_back(e->id + " (duplicate of " + seen[m.geometry_hash] + ")");
        continue;
      }
      seen[m.geometry_hash] = e->id;
      library.meshes_.push_back(std::move(m));
    }
  }
  if (library.meshes_.empty())
    throw MeshError("the mesh library is empty for this selection (check --source/--split)");
  if (log)
    *log << "[meshes] " << library.meshes_.size() << " meshes loaded\n";
  return library;
}

std::vector<const LibraryMesh*> MeshLibrary::all() const {
  std::vector<const LibraryMesh*> out;
  for (const auto& m : meshes_)
    out.push_back(&m);
  return out;
}

std::vector<const LibraryMesh*> MeshLibrary::split(const std::string& name) const {
  std::vector<const LibraryMesh*> out;
  for (const auto& m : meshes_) {
    if (m.entry.split == name)
      out.push_back(&m);
  }
  return out;
}

std::string MeshLibrary::manifestJson() const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : meshes_) {
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(m.geometry_hash));
    out.push_back(
        {{"id", m.entry.id},
         {"class", m.entry.object_class},
         {"split", m.entry.split},
         {"package", m.source.package},
         {"licence", m.source.licence},
         {"file", m.source.root + "/" + (m.source.archive.empty() ? "" : m.source.archive + ":") +
                      m.entry.file},
         {"length_m", m.box.length},
         {"width_m", m.box.width},
         {"height_m", m.box.height},
         {"triangles", m.mesh.triangles.size()},
         {"geometry_hash", hash}});
    if (!m.entry.parts.empty())  // only then, so that older manifests stay byte-identical
      out.back()["parts"] = m.entry.parts;
  }
  return out.dump(2);
}

}  // namespace lidar_completion

#include "lidar_completion/sim/dataset.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "lidar_completion/core/folder_lock.h"
#include "lidar_completion/core/hashing.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/core/parallel.h"
#include "lidar_completion/sim/kitti.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  return splitmix64Mix(a * 0x9E3779B97F4A7C15ull ^
                       (b + 0x7F4A7C159E3779B9ull + (a << 6) + (a >> 2)));
}

std::string viewName(std::size_t view) {
  std::ostringstream out;
  out << std::setw(3) << std::setfill('0') << view;
  return out.str();
}

/// The azimuth interval covering a box seen from the origin, widened by `margin` radians.
std::pair<double, double> azimuthSpan(const OrientedBox& box, double margin) {
  const double center = std::atan2(box.center.y(), box.center.x());
  double lo = 0, hi = 0;
  for (const auto& c : box.corners()) {
    double d = std::atan2(c.y(), c.x()) - center;
    d = std::remainder(d, 2 * M_PI);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return {center + lo - margin, center + hi + margin};
}

}  // namespace

void DatasetConfig::validate() const {
  if (out_dir.empty())
    throw std::invalid_argument("dataset: --out is required");
  if (views_per_mesh < 1)
    throw std::invalid_argument("dataset: views_per_mesh must be >= 1");
  if (complete_points < 1)
    throw std::invalid_argument("dataset: complete_points must be >= 1");
  if (min_partial_points < 1)
    throw std::invalid_argument("dataset: min_partial_points must be >= 1");
  if (max_attempts < 1)
    throw std::invalid_argument("dataset: max_attempts must be >= 1");
  if (!(min_distance > 0) || !(max_distance > min_distance)) {
    throw std::invalid_argument("dataset: need 0 < min_distance < max_distance");
  }
  if (num_threads < 1)
    throw std::invalid_argument("dataset: num_threads must be >= 1");
  lidar.validate();
  augmentation.validate();
}

namespace {

/// Settings that change the content: a resumed run must have the same ones. Augmentation keys
/// appear only when it is on, so sets made before it existed keep their settings.
nlohmann::json contentSettings(const DatasetConfig& config) {
  nlohmann::json settings{{"seed", config.seed},
                          {"views_per_mesh", config.views_per_mesh},
                          {"complete_points", config.complete_points},
                          {"min_partial_points", config.min_partial_points},
                          {"min_distance", config.min_distance},
                          {"max_distance", config.max_distance},
                          {"max_other_cars", config.max_other_cars},
                          {"poles", config.poles},
                          {"lidar",
                           {{"azimuth_steps", config.lidar.azimuth_steps},
                            {"range_noise_sigma", config.lidar.range_noise_sigma},
                            {"dropout", config.lidar.dropout},
                            {"mount_height", config.lidar.mount_height},
                            {"max_range", config.lidar.max_range}}}};
  const ShapeAugmentationConfig& a = config.augmentation;
  if (a.variants_per_mesh > 0) {
    settings["augmentation"] = {
        {"variants_per_mesh", a.variants_per_mesh}, {"views_per_variant", config.views_per_variant},
        {"length", {a.min_length, a.max_length}},   {"width", {a.min_width, a.max_width}},
        {"height", {a.min_height, a.max_height}},   {"max_scale_change", a.max_scale_change},
        {"max_overhang", a.max_overhang},           {"max_cabin_shift", a.max_cabin_shift},
        {"max_roof_change", a.max_roof_change},     {"max_taper", a.max_taper}};
    // Recorded only when on, so that the settings of sets made before splicing still match.
    if (a.splice_probability > 0) {
      settings["augmentation"]["splice_probability"] = a.splice_probability;
      settings["augmentation"]["max_splice_offset"] = a.max_splice_offset;
    }
  }
  return settings;
}

void checkOrWriteSettings(const fs::path& root, const nlohmann::json& settings,
                          const std::string& out_dir) {
  const fs::path settings_path = root / "settings.json";
  if (fs::exists(settings_path)) {
    std::ifstream in(settings_path);
    const nlohmann::json previous = nlohmann::json::parse(in, nullptr, false);
    if (previous != settings) {
      throw std::runtime_error(out_dir + " holds a data set made with other settings (" +
                               settings_path.string() + "); choose another --out or remove it");
    }
  } else {
    writeFileAtomically(settings_path.string(), settings.dump(2) + "\n");
  }
}

/// The resume log: records of views already written (a line cut by an interrupted run, or one
/// whose file is gone, is dropped and its view made again).
std::vector<nlohmann::json> readResumeLog(const fs::path& root) {
  // A view made again (its file had gone) is logged twice: the last line wins.
  std::map<std::pair<std::string, std::size_t>, nlohmann::json> latest;
  std::ifstream in(root / "views.jsonl");
  std::string line;
  while (in && std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("mesh") || !j.contains("partial") || !j.contains("view"))
      continue;
    if (fs::exists(root / j["partial"].get<std::string>()))
      latest[{j["mesh"].get<std::string>(), j["view"].get<std::size_t>()}] = j;
  }
  std::vector<nlohmann::json> records;
  for (auto& [key, j] : latest)
    records.push_back(std::move(j));
  return records;
}

/// Where a mesh's complete cloud goes. Variants' clouds sit apart from the meshes', so that
/// <split>/complete stays the unmodified meshes (the MMD bank of `eval` and the node).
std::string completePath(const LibraryMesh& mesh) {
  const bool variant = sourceMeshId(mesh.entry.id) != mesh.entry.id;
  return mesh.entry.split + (variant ? "/complete_variants/" : "/complete/") + mesh.entry.id +
         ".pcd";
}

/// The visible-surface cloud beside a complete cloud: <split>/F/<mesh>.pcd ->
/// <split>/visible_F/<mesh>.pcd (complete/ and complete_variants/ alike).
fs::path visibleCompletePath(const fs::path& complete) {
  return complete.parent_path().parent_path() /
         ("visible_" + complete.parent_path().filename().string()) / complete.filename();
}

/// The meshes to scan: the library's, then the variants of its training meshes.
std::vector<LibraryMesh> makeVariants(const MeshLibrary& library, const DatasetConfig& config) {
  std::vector<LibraryMesh> variants;
  const std::vector<const LibraryMesh*> train = library.split("train");
  for (const LibraryMesh* mesh : train) {
    for (std::size_t v = 1; v <= config.augmentation.variants_per_mesh; ++v) {
      variants.push_back(makeVariant(*mesh, config.augmentation, v, config.seed, train));
    }
  }
  return variants;
}

/// One view of `mesh`: a street scene around it, a sector of the sweep, the points in its box.
/// Returns the view's record, or nothing when every attempt gave too few points.
std::optional<nlohmann::json> simulateView(const LibraryMesh& mesh, std::size_t view,
                                           const std::vector<const LibraryMesh*>& others,
                                           const LidarSimulator& simulator,
                                           const DatasetConfig& config, const fs::path& root) {
  for (std::size_t attempt = 0; attempt < config.max_attempts; ++attempt) {
    const std::uint64_t seed = mix(mix(mix(config.seed, fnv1a(mesh.entry.id)), view), attempt);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    StreetScene scene(config.lidar.mount_height);
    const double distance =
        config.min_distance + unit(rng) * (config.max_distance - config.min_distance);
    const double azimuth = 2 * M_PI * unit(rng) - M_PI;
    const SceneObject& target =
        scene.addCar(mesh, distance * std::cos(azimuth), distance * std::sin(azimuth),
                     2 * M_PI * unit(rng) - M_PI, 0);
    const OrientedBox target_box = target.box;
    const std::size_t other_cars =
        static_cast<std::size_t>(unit(rng) * static_cast<double>(config.max_other_cars + 1));
    for (std::size_t c = 0; c < other_cars; ++c) {
      const LibraryMesh& other =
          *others[static_cast<std::size_t>(unit(rng) * static_cast<double>(others.size())) %
                  others.size()];
      const double r = 3 + unit(rng) * (config.max_distance + 5),
                   a = azimuth + (unit(rng) - 0.5) * 1.2;
      const double x = r * std::cos(a), y = r * std::sin(a);
      if (!scene.collides(other, x, y, 0.5))
        scene.addCar(other, x, y, 2 * M_PI * unit(rng) - M_PI, static_cast<int>(c + 1));
    }
    for (std::size_t p = 0; p < config.poles; ++p) {
      const double r = 3 + unit(rng) * config.max_distance, a = azimuth + (unit(rng) - 0.5) * 1.5;
      const double x = r * std::cos(a), y = r * std::sin(a);
      if (!target_box.contains({x, y, target_box.center.z()}, 0.5))
        scene.addPole(x, y);
    }
    const auto span = azimuthSpan(target_box, 0.02);
    const Sweep sweep = simulator.sector(scene.rays(), span.first, span.second, seed);
    const auto observations = observe(sweep, {scene.objects().front()});
    const ObjectObservation& o = observations.front();
    if (o.partial_canonical.size() < config.min_partial_points)
      continue;
    const std::string& split = mesh.entry.split;
    const std::string rel_partial =
        split + "/partial/" + mesh.entry.id + "/" + viewName(view) + ".pcd";
    const std::string rel_box = split + "/boxes/" + mesh.entry.id + "/" + viewName(view) + ".txt";
    fs::create_directories((root / rel_partial).parent_path());
    fs::create_directories((root / rel_box).parent_path());
    writeBoxCorners((root / rel_box).string(), o.corners);
    savePointCloud((root / rel_partial).string(), o.partial_canonical);
    return nlohmann::json{{"mesh", mesh.entry.id},
                          {"source_mesh", sourceMeshId(mesh.entry.id)},
                          {"split", split},
                          {"class", mesh.entry.object_class},
                          {"view", view},
                          {"partial", rel_partial},
                          {"box", rel_box},
                          {"complete", completePath(mesh)},
                          {"points", o.partial_canonical.size()},
                          {"points_on_car", o.hits_on_object},
                          {"distance_m", o.distance},
                          {"attempt", attempt}};
  }
  return std::nullopt;
}

nlohmann::json variantsJson(const std::vector<LibraryMesh>& variants) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& v : variants) {
    out.push_back({{"id", v.entry.id},
                   {"source_mesh", sourceMeshId(v.entry.id)},
                   {"class", v.entry.object_class},
                   {"split", v.entry.split},
                   {"length_m", v.box.length},
                   {"width_m", v.box.width},
                   {"height_m", v.box.height}});
    if (!v.splice_partner.empty())
      out.back()["splice_partner"] = v.splice_partner;
  }
  return out;
}

}  // namespace

DatasetSummary buildDataset(const MeshLibrary& library, const std::vector<LaserCalibration>& lasers,
                            const DatasetConfig& config, const ProgressCallback& progress) {
  config.validate();
  const auto start = std::chrono::steady_clock::now();
  const fs::path root(config.out_dir);
  fs::create_directories(root);
  const FolderLock lock(root.string(), FolderLock::Wait::kBlock, "data set build");
  const nlohmann::json settings = contentSettings(config);
  checkOrWriteSettings(root, settings, config.out_dir);
  std::vector<nlohmann::json> records = readResumeLog(root);
  std::set<std::pair<std::string, std::size_t>> done;
  for (const auto& r : records)
    done.insert({r["mesh"].get<std::string>(), r["view"].get<std::size_t>()});
  std::ofstream log(root / "views.jsonl", std::ios::app);
  std::mutex mutex;

  const LidarSimulator simulator(lasers, config.lidar);
  const std::vector<LibraryMesh> variants = makeVariants(library, config);
  std::vector<const LibraryMesh*> meshes = library.all();
  for (const auto& v : variants)
    meshes.push_back(&v);
  const std::size_t variant_views =
      config.views_per_variant > 0 ? config.views_per_variant : config.views_per_mesh;
  struct Job {
    const LibraryMesh* mesh;
    std::size_t view;
  };
  std::vector<Job> jobs;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const std::size_t views = m < library.meshes().size() ? config.views_per_mesh : variant_views;
    for (std::size_t v = 0; v < views; ++v)
      jobs.push_back({meshes[m], v});
  }
  DatasetSummary summary;
  std::size_t finished = 0;
  // Complete clouds first (one per mesh or variant), then the views.
  parallelFor(meshes.size(), config.num_threads, [&](std::size_t m) {
    const LibraryMesh& mesh = *meshes[m];
    const fs::path path = root / completePath(mesh), visible = visibleCompletePath(path);
    const std::uint64_t seed = mix(config.seed, fnv1a(mesh.entry.id));
    for (const auto& [p, surface] :
         {std::pair{path, CompleteSurface::kMesh}, std::pair{visible, CompleteSurface::kVisible}}) {
      fs::create_directories(p.parent_path());
      if (fs::exists(p))  // a folder from before the visible surface gets it on a rerun
        continue;
      // Written aside (outside the folder, which is read whole as the MMD bank) and renamed: a
      // run killed mid-write leaves no truncated cloud behind.
      const fs::path part =
          root / (".part_" + p.parent_path().filename().string() + "_" + p.filename().string());
      savePointCloud(part.string(), completeCanonical(mesh, config.complete_points, seed, surface));
      fs::rename(part, p);
    }
  });
  parallelFor(jobs.size(), config.num_threads, [&](std::size_t j) {
    const LibraryMesh& mesh = *jobs[j].mesh;
    std::optional<nlohmann::json> record;
    const bool resumed = done.count({mesh.entry.id, jobs[j].view}) > 0;
    if (!resumed) {
      record = simulateView(mesh, jobs[j].view, library.split(mesh.entry.split), simulator, config,
                            root);
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (resumed) {
      ++summary.resumed;
      ++summary.views_per_split[mesh.entry.split];
    } else if (record) {
      log << record->dump() << "\n" << std::flush;
      records.push_back(*record);
      ++summary.written;
      ++summary.views_per_split[mesh.entry.split];
    } else {
      ++summary.failed;
    }
    if (progress)
      progress(++finished, jobs.size());
  });
  std::sort(records.begin(), records.end(), [](const auto& a, const auto& b) {
    return std::make_pair(a["mesh"].template get<std::string>(),
                          a["view"].template get<std::size_t>()) <
           std::make_pair(b["mesh"].template get<std::string>(),
                          b["view"].template get<std::size_t>());
  });
  nlohmann::json index{{"settings", settings},
                       {"meshes", nlohmann::json::parse(library.manifestJson())},
                       {"frame", "PCN canonical: box centre at 0, length along +x (= 1), up +y"},
                       {"views", records}};
  if (!variants.empty())
    index["variants"] = variantsJson(variants);
  // Atomic: a training run or evaluation may be opening the index while a rerun rewrites it.
  writeFileAtomically((root / "index.json").string(), index.dump(1) + "\n");
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

DatasetReader DatasetReader::open(const std::string& directory, const std::string& split,
                                  CompleteSurface surface) {
  const fs::path index_path = fs::path(directory) / "index.json";
  std::ifstream in(index_path);
  if (!in)
    throw std::runtime_error(index_path.string() +
                             ": no data set index (run `lidar_completion dataset`)");
  const nlohmann::json index = nlohmann::json::parse(in, nullptr, false);
  if (index.is_discarded() || !index.contains("views") || !index["views"].is_array()) {
    throw std::runtime_error(index_path.string() + ": malformed data set index");
  }
  DatasetReader reader;
  reader.directory_ = directory;
  reader.surface_ = surface;
  for (const auto& v : index["views"]) {
    if (v.value("split", "") != split)
      continue;
    DatasetSample s;
    s.mesh_id = v.value("mesh", "");
    s.source_mesh = v.value("source_mesh", sourceMeshId(s.mesh_id));
    s.split = split;
    s.object_class = v.value("class", "");
    s.view = v.value("view", 0);
    s.partial_path = (fs::path(directory) / v.value("partial", "")).string();
    s.complete_path = (fs::path(directory) / v.value("complete", "")).string();
    if (surface == CompleteSurface::kVisible)
      s.complete_path = visibleCompletePath(s.complete_path).string();
    s.box_path = (fs::path(directory) / v.value("box", "")).string();
    s.points = v.value("points", std::size_t{0});
    s.distance = v.value("distance_m", 0.0);
    reader.samples_.push_back(s);
  }
  return reader;
}

PointCloud DatasetReader::partial(std::size_t i) const {
  return loadPointCloud(samples_.at(i).partial_path);
}
PointCloud DatasetReader::complete(std::size_t i) const {
  const std::string& path = samples_.at(i).complete_path;
  if (surface_ == CompleteSurface::kVisible && !fs::exists(path))
    throw std::runtime_error(path +
                             ": no visible-surface cloud; run `lidar_completion dataset` "
                             "again with this folder's options to add them");
  return loadPointCloud(path);
}

BoxProportions DatasetReader::boxProportions(std::size_t i) const {
  const std::string& path = samples_.at(i).box_path;
  try {
    return BoxProportions::ofCorners(readBoxCorners(path));
  } catch (const InvalidInput& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace lidar_completion

#pragma once
/// Training pairs from simulated scans: a PCN-like layout of partial views per mesh (points inside
/// the box, canonical frame) and one complete cloud per mesh, split by mesh; and its reader.
///
/// Layout of a data set folder:
///   index.json                          seed, settings, meshes (manifest), views
///   views.jsonl                         one line per written view (the resume log)
///   <split>/complete/<mesh>.pcd         complete_points points, canonical frame
///   <split>/visible_complete/<mesh>.pcd the same count on the visible surface only
///                                       (sim/visible_surface.h)
///   <split>/partial/<mesh>/<view>.pcd   the partial view, canonical frame
///   <split>/boxes/<mesh>/<view>.txt     the box: 8 rows "x y z", sensor frame (PCN bboxes)
/// With shape augmentation, each variant "<mesh>~aNN" of a training mesh is one more mesh of the
/// train split: its views under partial/ and boxes/ as any mesh's, its complete cloud in
/// train/complete_variants/ and train/visible_complete_variants/ (so train/complete, the MMD bank,
/// stays the unmodified meshes);
/// index.json lists the variants' sizes.

#include <cstdint>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "lidar_completion/sim/augmentation.h"
#include "lidar_completion/sim/scene.h"

namespace lidar_completion {

struct DatasetConfig {
  std::string out_dir;
  std::size_t views_per_mesh = 8;
  std::uint64_t seed = 1;
  std::size_t complete_points = 16384;
  /// Views with fewer points inside the box are drawn again (up to max_attempts).
  std::size_t min_partial_points = 10;
  std::size_t max_attempts = 20;
  double min_distance = 4.0, max_distance = 40.0;  ///< target car, metres
  std::size_t max_other_cars = 4;                  ///< occluding cars around the target
  std::size_t poles = 4;
  int num_threads = 1;
  LidarConfig lidar;
  /// Deformed variants of the training meshes (off by default: the default set, and the MMD
  /// bank made from it, hold the unmodified meshes). Validation and test meshes are never
  /// augmented, so no variant of them is trained on.
  ShapeAugmentationConfig augmentation;
  /// Views of each variant; 0 = views_per_mesh.
  std::size_t views_per_variant = 0;
  void validate() const;
};

struct DatasetSummary {
  std::size_t written = 0, resumed = 0, failed = 0;
  std::map<std::string, std::size_t> views_per_split;
  double seconds = 0;
};

/// Progress: views done (written or resumed) out of the total.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

/// Writes (or completes, when the folder holds a partial run with the same settings) the data set.
/// Deterministic for a seed: each view's scene and noise depend only on (seed, mesh, view).
/// Two processes building the same folder (two experiment streams on a fresh machine) do not
/// both write it: the second waits on an exclusive lock (`DIR/.lock`, flock) until the first is
/// done, then finds its views done. Readers need no lock: the index is replaced atomically.
DatasetSummary buildDataset(const MeshLibrary& library, const std::vector<LaserCalibration>& lasers,
                            const DatasetConfig& config, const ProgressCallback& progress = {});

struct DatasetSample {
  std::string mesh_id;      ///< the mesh or variant ("<mesh>~aNN") the view was cast from
  std::string source_mesh;  ///< the unmodified mesh it derives from
  std::string split, object_class;
  int view = 0;
  std::string partial_path, complete_path, box_path;
  std::size_t points = 0;
  double distance = 0;
};

/// Reads a data set folder (index.json). Throws std::runtime_error naming the file on a missing
/// or malformed index, and a PointCloudIoError on a bad cloud.
class DatasetReader {
 public:
  /// surface: which complete cloud complete() returns (complete/ or visible_complete/).
  static DatasetReader open(const std::string& directory, const std::string& split,
                            CompleteSurface surface = CompleteSurface::kMesh);
  const std::vector<DatasetSample>& samples() const { return samples_; }
  PointCloud partial(std::size_t i) const;
  /// Throws std::runtime_error naming the file and the fix when a folder made before the
  /// visible surface lacks it.
  PointCloud complete(std::size_t i) const;
  /// The proportions of view i's box (boxes/<mesh>/<view>.txt): the canonical frame's width and
  /// height. Throws std::runtime_error naming the file when it is missing or malformed.
  BoxProportions boxProportions(std::size_t i) const;
  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
  CompleteSurface surface_ = CompleteSurface::kMesh;
  std::vector<DatasetSample> samples_;
};

}  // namespace lidar_completion

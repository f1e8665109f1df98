#pragma once
/// Training pairs from simulated scans: a PCN-like layout of partial views per mesh (points inside
/// the box, canonical frame) and one complete cloud per mesh, split by mesh; and its reader.
///
/// Layout of a data set folder:
///   index.json                          seed, settings, meshes (manifest), views
///   views.jsonl                         one line per written view (the resume log)
///   <split>/complete/<mesh>.pcd         complete_points points, canonical frame
///   <split>/partial/<mesh>/<view>.pcd   the partial view, canonical frame
///   <split>/boxes/<mesh>/<view>.txt     the box: 8 rows "x y z", sensor frame (PCN bboxes)

#include <cstdint>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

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
DatasetSummary buildDataset(const MeshLibrary& library, const std::vector<LaserCalibration>& lasers,
                            const DatasetConfig& config, const ProgressCallback& progress = {});

struct DatasetSample {
  std::string mesh_id, split, object_class;
  int view = 0;
  std::string partial_path, complete_path, box_path;
  std::size_t points = 0;
  double distance = 0;
};

/// Reads a data set folder (index.json). Throws std::runtime_error naming the file on a missing
/// or malformed index, and a PointCloudIoError on a bad cloud.
class DatasetReader {
 public:
  static DatasetReader open(const std::string& directory, const std::string& split);
  const std::vector<DatasetSample>& samples() const { return samples_; }
  PointCloud partial(std::size_t i) const;
  PointCloud complete(std::size_t i) const;
  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
  std::vector<DatasetSample> samples_;
};

/// The network input for a partial cloud: all its real points when it has at most `max_points`,
/// else `max_points` of them drawn uniformly without replacement. Never padded, never upsampled.
PointCloud sampleInput(const PointCloud& partial, std::size_t max_points, std::mt19937_64& rng);

}  // namespace lidar_completion

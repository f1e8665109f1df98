#pragma once
/// Training data in memory and the batches drawn from it (private to the train layer): partial
/// views packed into one tensor without padding (optionally also padded), ground truth as random
/// subsets of the complete clouds, and a rank's shard of a global batch. Canonical frame.

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "lidar_completion/core/point_cloud.h"
#include "lidar_completion/sim/dataset.h"
#include "lidar_completion/train/train_config.h"

namespace lidar_completion {

struct Batch {
  at::Tensor packed;   ///< [P, 3] real input points of every element, element by element
  at::Tensor lengths;  ///< [B] int64, points per element (sum P)
  at::Tensor padded;   ///< [B, N, 3] the same points zero-padded (only when asked for)
  at::Tensor gt;       ///< [B, gt_points, 3] random subsets of the complete clouds
  at::Tensor box;      ///< [B, 2] float32 box proportions (width, height); only when given
};

/// Partial inputs packed (no padding reaches the network or the losses), optionally also as a
/// padded batch with lengths; ground truth as random subsets of the complete clouds (gt_points
/// each, repeated cyclically when a cloud has fewer). Every input keeps at most max_input points.
/// `boxes`: per element its box proportions (empty: no Batch::box).
Batch makeBatch(const std::vector<const PointCloud*>& partials,
                const std::vector<const PointCloud*>& completes, int max_input, int gt_points,
                std::mt19937_64& rng, bool with_padded,
                const std::vector<BoxProportions>& boxes = {});

/// The proportions as a [B, 2] float32 tensor (width, height).
at::Tensor boxTensor(const std::vector<BoxProportions>& boxes);

/// One draw of TrainConfig's box noise: p' = scale R_up(yaw) p + (along, 0, across) in the
/// canonical frame (x length, y up, z across), yaw including the 180-degree flip.
struct BoxNoiseDraw {
  double along = 0, across = 0, scale = 1, yaw = 0;
  static BoxNoiseDraw sample(const TrainConfig& config, std::mt19937_64& rng);
  PointCloud apply(const PointCloud& cloud) const;
};

/// Elements [first, first + count) of a batch: a rank's shard of the global batch, cut from the
/// whole batch so that every element's random sampling is the one a single process would draw.
Batch shardOf(const Batch& batch, std::int64_t first, std::int64_t count);

/// Every cloud of the run in memory, each complete cloud once (per mesh or variant).
struct TrainingData {
  std::vector<PointCloud> partials;      ///< per training view
  std::vector<BoxProportions> boxes;     ///< per training view: its box's (box_input only)
  std::vector<std::size_t> complete_of;  ///< per training view: its entry of `completes`
  std::vector<PointCloud> completes;     ///< per training mesh
  std::vector<std::vector<std::size_t>> views_of;  ///< per entry of `completes`: its views
  std::vector<PointCloud> val_partials, val_completes;
  std::vector<BoxProportions> val_boxes;  ///< box_input only
  /// The source meshes trained on and the training views of each (variants included).
  std::map<std::string, std::size_t> views_per_source_mesh;
};

/// The source meshes a run trains on, sorted: every one of `train` for source_meshes 0; else
/// their names, sorted and shuffled by source_mesh_seed (std::mt19937_64, Fisher-Yates), cut to
/// the first source_meshes, so that subsets drawn with one seed nest. Throws
/// std::invalid_argument naming the key when `train` has fewer.
std::vector<std::string> chooseSourceMeshes(const std::vector<DatasetSample>& train,
                                            int source_meshes, std::uint64_t source_mesh_seed);

/// Reads the training views (of the chosen source meshes) and their complete clouds and
/// config.val_samples validation views spread over the validation meshes; throws when the set
/// has no training views.
TrainingData loadTrainingData(const TrainConfig& config);

}  // namespace lidar_completion

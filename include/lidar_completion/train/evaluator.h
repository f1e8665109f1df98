#pragma once
/// Evaluating a completion model as the paper does: CD-L1 x1e3, CD-L2 x1e3 and F1@1% on a data
/// set split of unseen meshes; Fidelity x1e3 and MMD x1e3 on KITTI-layout cars (and on real
/// canonical-frame scans); Consistency per track (mean CD-L1 between consecutive completions).

#include <map>
#include <string>
#include <vector>

#include "lidar_completion/core/point_cloud.h"
#include "lidar_completion/core/surface_projection.h"

namespace lidar_completion {

struct EvalConfig {
  std::string model_path;
  std::string dataset;  ///< `lidar_completion dataset` folder ("" = skip)
  std::string split = "test";
  /// The split's ground truth: "mesh" (every triangle: complete/) or "visible" (the surface a
  /// sensor outside the car could see: visible_complete/, sim/visible_surface.h).
  std::string complete_surface = "mesh";
  std::vector<std::string> kitti_sets;  ///< PCN KITTI layout folders (kitti-cars output)
  std::vector<std::string> real_scans;  ///< clouds already in the canonical frame
  /// MMD reference bank: a folder of complete clouds; default <dataset>/train/complete (the
  /// training meshes, our stand-in for PCN's ShapeNet cars).
  std::string bank;
  std::string out_dir;  ///< results.json, results.md, grid.png ("" = none)
  double tau = 0.01;
  int limit = 0;  ///< at most this many samples per set (0 = all)
  int num_threads = 2;
  /// Applied to every completion (model/completer.h); radius 0 measures the network's own points.
  SurfaceProjectionConfig surface_projection;
};

struct SetMetrics {
  std::size_t samples = 0;
  std::map<std::string, double> mean;    ///< metric -> mean (x1e3 where the paper scales)
  std::map<std::string, double> stddev;  ///< across samples
};

struct EvalResult {
  std::map<std::string, SetMetrics> sets;  ///< "test", "kitti:<folder>", "real"
  std::string markdown;                    ///< a table of every set
  double seconds = 0;
};

/// Throws ModelError / std::runtime_error with the reason on a bad model or data.
EvalResult evaluate(const EvalConfig& config);

/// Consistency: mean CD-L1 between completions of the same track in consecutive frames; each
/// track lists its completions in frame order. Tracks with one completion contribute nothing.
double consistency(const std::vector<std::vector<PointCloud>>& tracks);

}  // namespace lidar_completion

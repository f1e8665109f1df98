#pragma once
/// Completion metrics without torch (definitions: docs/LOSSES.md). Distances in the clouds' unit;
/// the paper reports CD-L1, CD-L2, Fidelity and MMD multiplied by 1e3 (callers scale).

#include <cstddef>
#include <string>
#include <vector>

#include "lidar_completion/core/nearest_neighbor.h"
#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

struct ChamferMetrics {
  double cd_l1 = 0;      ///< (mean_x d + mean_y d) / 2
  double cd_l2 = 0;      ///< mean_x d^2 + mean_y d^2 (not halved)
  double precision = 0;  ///< share of pred points with d < tau
  double recall = 0;     ///< share of gt points with d < tau
  double f_score = 0;    ///< 2PR / (P + R), 0 when P + R = 0
};

/// CD-L1, CD-L2 and F-score@tau between a prediction and a ground truth (tau = 0.01 is "F1@1%"
/// in the canonical frame). Throws InvalidInput on an empty or non-finite cloud.
ChamferMetrics chamferMetrics(const PointCloud& pred, const PointCloud& gt, double tau = 0.01,
                              const NearestNeighborConfig& config = {});

/// Fidelity: mean over input points of the squared distance to the nearest output point.
double fidelity(const PointCloud& input, const PointCloud& output,
                const NearestNeighborConfig& config = {});

/// A bank of complete reference clouds for MMD, with one KD-tree per cloud built once.
class ReferenceBank {
 public:
  explicit ReferenceBank(std::vector<PointCloud> clouds, std::vector<std::string> names = {});
  /// Loads every .pcd and .ply file of a directory (sorted by name). Throws PointCloudIoError
  /// when the directory is missing or holds no cloud.
  static ReferenceBank loadDirectory(const std::string& directory);

  struct Match {
    double cd_l2;       ///< CD-L2 to the closest bank cloud
    std::size_t index;  ///< which bank cloud
  };
  /// The exact minimum over the bank of CD-L2(completion, bank cloud). Accumulation of each
  /// candidate stops as soon as it exceeds the best so far, which keeps the result exact.
  Match closest(const PointCloud& completion) const;

  std::size_t size() const { return clouds_.size(); }
  const PointCloud& cloud(std::size_t i) const { return clouds_[i]; }
  const std::string& name(std::size_t i) const { return names_[i]; }

 private:
  std::vector<PointCloud> clouds_;
  std::vector<std::string> names_;
  std::vector<KdTree<double>> trees_;
};

/// MMD: mean over completions of the CD-L2 to the closest bank cloud.
double minimumMatchingDistance(const std::vector<PointCloud>& completions,
                               const ReferenceBank& bank);

}  // namespace lidar_completion

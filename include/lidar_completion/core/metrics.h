#pragma once
/// Completion metrics without torch (definitions: docs/LOSSES.md). Distances in the clouds' unit;
/// the paper reports CD-L1, CD-L2, Fidelity and MMD multiplied by 1e3 (callers scale).

#include <cstddef>
#include <string>
#include <vector>

#include "lidar_completion/core/nearest_neighbor.h"
#include "lidar_completion/core/point_cloud.h"
#include "lidar_completion/core/reference_bank.h"

namespace lidar_completion {

struct ChamferMetrics {
  double cd_l1 = 0;            ///< (mean_x d + mean_y d) / 2
  double cd_l1_to_truth = 0;   ///< mean_x d: how far the output lies off the truth (accuracy)
  double cd_l1_to_output = 0;  ///< mean_y d: how far the truth lies from the output (coverage)
  double cd_l2 = 0;            ///< mean_x d^2 + mean_y d^2 (not halved)
  double precision = 0;        ///< share of pred points with d < tau
  double recall = 0;           ///< share of gt points with d < tau
  double f_score = 0;          ///< 2PR / (P + R), 0 when P + R = 0
};

/// CD-L1, CD-L2 and F-score@tau between a prediction and a ground truth (tau = 0.01 is "F1@1%"
/// in the canonical frame). Throws InvalidInput on an empty or non-finite cloud.
ChamferMetrics chamferMetrics(const PointCloud& pred, const PointCloud& gt, double tau = 0.01,
                              const NearestNeighborConfig& config = {});

/// The top of the truth's lowest band: the canonical y (up) of its lowest point plus `band`. In the
/// canonical frame (length 1) band = 0.1 is about 45 cm of a 4.5 m car: the wheels below the
/// sills, the sills and the bumpers' lower edges, where the wheels are judged. Throws InvalidInput
/// on an empty or non-finite cloud or a band <= 0.
double lowBandTop(const PointCloud& gt, double band = 0.1);

/// The points of `cloud` whose canonical y is at most `top`.
PointCloud pointsBelow(const PointCloud& cloud, double top);

/// Per point of `gt`: whether a point of `cloud` lies within `tau` of it. Throws InvalidInput on
/// an empty or non-finite `cloud` or a tau <= 0.
std::vector<bool> coveredPoints(const PointCloud& cloud, const PointCloud& gt, double tau = 0.01,
                                const NearestNeighborConfig& config = {});

/// Share of `gt`'s points that have a point of `cloud` within `tau` (F-score's recall of `gt`
/// by `cloud`). 0 for an empty `gt`; throws as coveredPoints.
double coverage(const PointCloud& cloud, const PointCloud& gt, double tau = 0.01,
                const NearestNeighborConfig& config = {});

/// The band's precision: the share of `output`'s points at or below the truth's lowBandTop that
/// lie within `tau` of the truth (a completion that draws the body side over the wheel arches
/// keeps what it is shown there but loses it). NaN when the output has no point in the band;
/// throws as lowBandTop on a bad truth.
double lowBandPrecision(const PointCloud& output, const PointCloud& gt, double tau = 0.01,
                        const NearestNeighborConfig& config = {});

/// Share of true entries of a mask; 0 for an empty one.
double trueShare(const std::vector<bool>& mask);

/// Of the points `shown` marks (the truth the input covers), the share `kept` marks too (the truth
/// the completion covers): what a completion keeps of what was seen. NaN when none is shown.
double keptShare(const std::vector<bool>& shown, const std::vector<bool>& kept);

/// Fidelity: mean over input points of the squared distance to the nearest output point.
double fidelity(const PointCloud& input, const PointCloud& output,
                const NearestNeighborConfig& config = {});

/// Fidelity against an output indexed once: fidelity(input, output.points) without a tree build.
double fidelity(const PointCloud& input, const IndexedCloud& output);

/// CD-L1 of two indexed clouds: chamferMetrics(x.points, y.points).cd_l1 (summed in the same
/// order, so the same value) without building their trees. Throws InvalidInput on a non-finite
/// cloud.
double chamferL1(const IndexedCloud& x, const IndexedCloud& y);

/// MMD: mean over completions of the CD-L2 to the closest bank cloud.
double minimumMatchingDistance(const std::vector<PointCloud>& completions,
                               const ReferenceBank& bank);

}  // namespace lidar_completion

#pragma once
/// Differentiable nearest-neighbour distances in libtorch. The search runs on the core engine
/// without gradient; distances are then recomputed from the gathered points, so autograd reaches
/// the prediction (and the ground truth when it requires grad).

#include <ATen/core/Tensor.h>

#include "lidar_completion/core/nearest_neighbor.h"
#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

/// Squared distances are clamped from below at this value before any square root (as the
/// paper's code does), so d >= 3.16e-5 and gradients stay finite at coincident points.
constexpr double kMinSquaredDistance = 1e-9;

struct ChamferOptions {
  /// Optional int64 [B]: element b of `pred` uses only its first pred_lengths[b] points (a ragged
  /// batch stored padded). Undefined = all N points. Padded rows are never searched or counted.
  at::Tensor pred_lengths;
  /// Optional int64 [B], the same for `gt`.
  at::Tensor gt_lengths;
  /// Compute gt -> pred as well as pred -> gt (false for one-sided terms).
  bool both_directions = true;
  NearestNeighborConfig nearest_neighbor;
};

/// Nearest pairs of a batch. Shapes use B = batch, N = pred points, M = gt points; tensors on
/// padded rows hold index 0, squared distance 0 and mask 0.
struct NearestPairs {
  at::Tensor pred_to_gt_index;    ///< int64 [B, N]: nearest gt point of each pred point
  at::Tensor pred_to_gt_squared;  ///< [B, N], dtype of pred, differentiable, >= kMinSquaredDistance
  at::Tensor pred_mask;           ///< [B, N], dtype of pred: 1 real point, 0 padding
  at::Tensor pred_counts;         ///< [B], dtype of pred: real points per element
  at::Tensor gt_to_pred_index;    ///< int64 [B, M] (undefined when one-sided)
  at::Tensor gt_to_pred_squared;  ///< [B, M] (undefined when one-sided)
  at::Tensor gt_mask;             ///< [B, M]
  at::Tensor gt_counts;           ///< [B]
};

/// pred: [B, N, 3], gt: [B, M, 3]; float32 or float64, same dtype, CPU, finite. Non-contiguous
/// inputs are accepted (copied). Throws InvalidInput on a wrong rank, last dimension != 3,
/// mismatched batch or dtype, a non-CPU device, an empty element, or a NaN/Inf coordinate.
NearestPairs nearestPairs(const at::Tensor& pred, const at::Tensor& gt,
                          const ChamferOptions& options = {});

/// Farthest point sampling of every element of a [B, M, 3] tensor down to `count` points
/// ([B, count, 3], differentiable through the gather).
at::Tensor farthestPointSubset(const at::Tensor& points, std::int64_t count);

}  // namespace lidar_completion

#include "lidar_completion/losses/low_band.h"

#include <torch/torch.h>

#include <stdexcept>
#include <string>

namespace lidar_completion {
namespace {

void checkBand(double band) {
  if (!(band > 0 && band <= 1))
    throw std::invalid_argument("low band must be in (0, 1], got " + std::to_string(band));
}

/// Per element [B]: the mean of `distance` [B, K] over the points of `points` [B, K, 3] with y at
/// most `top` [B, 1] (and `mask` 1); 0 for an element with none. Which points count has no
/// gradient.
torch::Tensor bandMean(const torch::Tensor& distance, const torch::Tensor& points,
                       const torch::Tensor& top, const torch::Tensor& mask) {
  torch::Tensor in_band;
  {
    torch::NoGradGuard no_grad;
    in_band = (points.select(2, 1) <= top).to(distance.scalar_type()) * mask;
  }
  return (distance * in_band).sum(1) / in_band.sum(1).clamp_min(1);
}

torch::Tensor bandTop(const at::Tensor& gt, double band) {
  torch::NoGradGuard no_grad;
  return std::get<0>(gt.select(2, 1).min(1, true)) + band;  // [B, 1]
}

}  // namespace

at::Tensor lowBandPrecisionLoss(const at::Tensor& pred, const at::Tensor& gt, double band,
                                const ChamferOptions& options) {
  return lowBandMissLoss(pred, gt, band, 0.0, options);  // every band point's distance counts
}

at::Tensor lowBandChamferLoss(const at::Tensor& pred, const at::Tensor& gt, double band,
                              const ChamferOptions& options) {
  checkBand(band);
  ChamferOptions both = options;
  both.both_directions = true;
  const NearestPairs pairs = nearestPairs(pred, gt, both);
  const torch::Tensor top = bandTop(gt, band);
  const torch::Tensor precision =
      bandMean(pairs.pred_to_gt_squared.sqrt(), pred, top, pairs.pred_mask);
  const torch::Tensor coverage = bandMean(pairs.gt_to_pred_squared.sqrt(), gt, top, pairs.gt_mask);
  return ((precision + coverage) / 2).mean();
}

at::Tensor lowBandMissLoss(const at::Tensor& pred, const at::Tensor& gt, double band, double margin,
                           const ChamferOptions& options) {
  checkBand(band);
  if (!(margin >= 0 && margin < 1))
    throw std::invalid_argument("low band miss margin must be in [0, 1), got " +
                                std::to_string(margin));
  ChamferOptions one_sided = options;
  one_sided.both_directions = false;
  const NearestPairs pairs = nearestPairs(pred, gt, one_sided);
  const torch::Tensor excess = (pairs.pred_to_gt_squared.sqrt() - margin).clamp_min(0);
  return bandMean(excess, pred, bandTop(gt, band), pairs.pred_mask).mean();
}

}  // namespace lidar_completion

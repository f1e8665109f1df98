#include "lidar_completion/losses/low_band.h"

#include <torch/torch.h>

#include <stdexcept>
#include <string>

namespace lidar_completion {

at::Tensor lowBandPrecisionLoss(const at::Tensor& pred, const at::Tensor& gt, double band,
                                const ChamferOptions& options) {
  if (!(band > 0 && band <= 1))
    throw std::invalid_argument("low band must be in (0, 1], got " + std::to_string(band));
  ChamferOptions one_sided = options;
  one_sided.both_directions = false;
  const NearestPairs pairs = nearestPairs(pred, gt, one_sided);
  const torch::Tensor distance = pairs.pred_to_gt_squared.sqrt();  // [B, N]
  torch::Tensor in_band;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor top = std::get<0>(gt.select(2, 1).min(1, true)) + band;  // [B, 1]
    in_band = (pred.select(2, 1) <= top).to(distance.scalar_type()) * pairs.pred_mask;
  }
  const torch::Tensor per_element = (distance * in_band).sum(1) / in_band.sum(1).clamp_min(1);
  return per_element.mean();
}

}  // namespace lidar_completion

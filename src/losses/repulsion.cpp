#include "lidar_completion/losses/repulsion.h"

#include <torch/torch.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_completion/core/nearest_neighbor.h"
#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {
namespace {

/// For every point of element b, its `neighbors` nearest other points closer than radius: flat
/// indices into [B * K] of each (point, neighbour) pair.
void closePairs(const at::Tensor& points, std::int64_t b, double radius, int neighbors,
                std::vector<std::int64_t>& first, std::vector<std::int64_t>& second) {
  const at::Tensor element = points[b].to(torch::kDouble).contiguous();
  const auto k = element.size(0);
  const double* data = element.data_ptr<double>();
  const CloudView<double> cloud{data, static_cast<std::size_t>(k)};
  requireFiniteNonEmpty(cloud, "repulsion: pred");
  const KdTree<double> tree(cloud);
  std::vector<std::int64_t> near;
  std::vector<double> squared;
  const double radius_squared = radius * radius;
  for (std::int64_t i = 0; i < k; ++i) {
    tree.nearestK(data + 3 * i, static_cast<std::size_t>(neighbors) + 1, near, squared);
    // k + 1 asked for: the point itself is among them, unless ties at distance 0 push it out.
    int taken = 0;
    for (std::size_t n = 0; n < near.size() && taken < neighbors; ++n) {
      if (near[n] == i || squared[n] >= radius_squared)
        continue;
      first.push_back(b * k + i);
      second.push_back(b * k + near[n]);
      ++taken;
    }
  }
}

}  // namespace

at::Tensor repulsionLoss(const at::Tensor& pred, double radius, int neighbors) {
  if (pred.dim() != 3 || pred.size(2) != 3 || pred.size(1) < 1 || !pred.is_floating_point() ||
      !pred.device().is_cpu()) {
    throw InvalidInput("repulsion: pred must be a CPU floating [B, K, 3] tensor, got " +
                       c10::str(pred.sizes()));
  }
  if (!(radius > 0 && radius <= 1))
    throw std::invalid_argument("repulsion: radius must be in (0, 1], got " +
                                std::to_string(radius));
  if (neighbors < 1 || neighbors > 64)
    throw std::invalid_argument("repulsion: neighbors must be in [1, 64], got " +
                                std::to_string(neighbors));
  std::vector<std::int64_t> first, second;
  {
    torch::NoGradGuard no_grad;
    const at::Tensor points = pred.detach();
    for (std::int64_t b = 0; b < pred.size(0); ++b)
      closePairs(points, b, radius, neighbors, first, second);
  }
  const double per_point = 1.0 / static_cast<double>(pred.size(0) * pred.size(1));
  if (first.empty())
    return (pred * 0).sum();  // zero, with pred's dtype and a gradient of zeros
  const at::Tensor flat = pred.reshape({-1, 3});
  const auto count = static_cast<std::int64_t>(first.size());
  const at::Tensor i = torch::from_blob(first.data(), {count}, torch::kLong).clone();
  const at::Tensor j = torch::from_blob(second.data(), {count}, torch::kLong).clone();
  // Squared distances clamped away from 0 so that coincident points get a finite gradient.
  const at::Tensor d =
      (flat.index_select(0, i) - flat.index_select(0, j)).pow(2).sum(1).clamp_min(1e-12).sqrt();
  return (radius - d).clamp_min(0).pow(2).sum() * per_point;
}

}  // namespace lidar_completion

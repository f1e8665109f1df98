#pragma once
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

/// Farthest point sampling: `count` indices into `cloud`, starting from index `start`, each
/// next point the one farthest from those already chosen. count must be in [1, cloud.size].
template <typename Scalar>
std::vector<std::int64_t> farthestPointSample(CloudView<Scalar> cloud, std::size_t count,
                                              std::size_t start = 0);

/// All of `cloud` when it has at most `max_points` points, else `max_points` of them drawn
/// uniformly without replacement (a partial Fisher-Yates shuffle driven by `rng`). Never padded,
/// never upsampled. The network input of training (a seeded generator per step) and of inference
/// (a fixed seed, so the same input gives the same output) alike.
PointCloud randomSubset(const PointCloud& cloud, std::size_t max_points, std::mt19937_64& rng);

/// randomSubset under a fixed seed: inference's subsample (the network's input, the surface
/// projection's measured points), so that the same input always gives the same output.
PointCloud fixedSubset(const PointCloud& cloud, std::size_t max_points);

}  // namespace lidar_completion

#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

/// Farthest point sampling: `count` indices into `cloud`, starting from index `start`, each
/// next point the one farthest from those already chosen. count must be in [1, cloud.size].
template <typename Scalar>
std::vector<std::int64_t> farthestPointSample(CloudView<Scalar> cloud, std::size_t count,
                                              std::size_t start = 0);

}  // namespace lidar_completion

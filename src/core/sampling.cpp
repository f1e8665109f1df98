#include "lidar_completion/core/sampling.h"

#include <limits>
#include <string>

namespace lidar_completion {

template <typename Scalar>
std::vector<std::int64_t> farthestPointSample(CloudView<Scalar> cloud, std::size_t count,
                                              std::size_t start) {
  if (count == 0 || count > cloud.size) {
    throw InvalidInput("farthest point sampling: asked for " + std::to_string(count) + " of " +
                       std::to_string(cloud.size) + " points");
  }
  if (start >= cloud.size)
    throw InvalidInput("farthest point sampling: start index out of range");
  std::vector<std::int64_t> chosen;
  chosen.reserve(count);
  std::vector<Scalar> nearest(cloud.size, std::numeric_limits<Scalar>::max());
  std::size_t current = start;
  for (std::size_t s = 0; s < count; ++s) {
    chosen.push_back(static_cast<std::int64_t>(current));
    const Scalar* c = cloud.point(current);
    std::size_t farthest = 0;
    Scalar farthest_distance = -1;
    for (std::size_t i = 0; i < cloud.size; ++i) {
      const Scalar* p = cloud.point(i);
      const Scalar dx = p[0] - c[0], dy = p[1] - c[1], dz = p[2] - c[2];
      const Scalar d = dx * dx + dy * dy + dz * dz;
      if (d < nearest[i])
        nearest[i] = d;
      if (nearest[i] > farthest_distance) {
        farthest_distance = nearest[i];
        farthest = i;
      }
    }
    current = farthest;
  }
  return chosen;
}

template std::vector<std::int64_t> farthestPointSample<float>(CloudView<float>, std::size_t,
                                                              std::size_t);
template std::vector<std::int64_t> farthestPointSample<double>(CloudView<double>, std::size_t,
                                                               std::size_t);

PointCloud randomSubset(const PointCloud& cloud, std::size_t max_points, std::mt19937_64& rng) {
  if (cloud.size() <= max_points)
    return cloud;
  std::vector<std::size_t> order(cloud.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  for (std::size_t i = 0; i < max_points; ++i) {
    std::uniform_int_distribution<std::size_t> pick(i, order.size() - 1);
    std::swap(order[i], order[pick(rng)]);
  }
  PointCloud out;
  out.reserve(max_points);
  for (std::size_t i = 0; i < max_points; ++i)
    out.push_back(cloud[order[i]]);
  return out;
}

PointCloud fixedSubset(const PointCloud& cloud, std::size_t max_points) {
  std::mt19937_64 rng(0x5eed);
  return randomSubset(cloud, max_points, rng);
}

}  // namespace lidar_completion

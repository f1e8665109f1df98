#include "lidar_completion/core/point_cloud.h"

#include <cmath>

namespace lidar_completion {

template <typename Scalar>
void requireFiniteNonEmpty(CloudView<Scalar> cloud, const std::string& what) {
  if (cloud.size == 0)
    throw InvalidInput(what + " is empty (0 points)");
  for (std::size_t i = 0; i < 3 * cloud.size; ++i) {
    if (!std::isfinite(cloud.xyz[i])) {
      throw InvalidInput(what + " has a non-finite coordinate (NaN or Inf) at point " +
                         std::to_string(i / 3));
    }
  }
}
template void requireFiniteNonEmpty<float>(CloudView<float>, const std::string&);
template void requireFiniteNonEmpty<double>(CloudView<double>, const std::string&);

AxisAlignedBox boundingBox(const PointCloud& cloud) {
  if (cloud.empty())
    throw InvalidInput("bounding box of an empty cloud");
  AxisAlignedBox box{cloud.front(), cloud.front()};
  for (const auto& p : cloud) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

PointCloud normalizeToUnitBox(const PointCloud& cloud) {
  const AxisAlignedBox box = boundingBox(cloud);
  const double longest = box.extent().maxCoeff();
  if (!(longest > 0.0))
    throw InvalidInput("cannot normalise a cloud whose points all coincide");
  PointCloud result;
  result.reserve(cloud.size());
  const Eigen::Vector3d center = box.center();
  for (const auto& p : cloud)
    result.push_back((p - center) / longest);
  return result;
}

}  // namespace lidar_completion

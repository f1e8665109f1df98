#include "lidar_completion/core/point_support.h"

#include <cmath>
#include <cstdint>

#include "lidar_completion/core/nearest_neighbor.h"

namespace lidar_completion {

Eigen::Vector3d mirrorInBox(const Eigen::Vector3d& p, const OrientedBox& box) {
  const Eigen::Vector3d across(-std::sin(box.yaw), std::cos(box.yaw), 0.0);
  return p - 2.0 * (p - box.center).dot(across) * across;
}

PointSupport pointSupport(const PointCloud& points, const PointCloud& measured,
                          const OrientedBox& box) {
  requireFiniteNonEmpty(view(measured), "the measured points");
  if (!points.empty())
    requireFiniteNonEmpty(view(points), "the completion");
  const KdTree<double> tree(view(measured));
  PointSupport support;
  support.seen_m.resize(points.size());
  support.mirror_m.resize(points.size());
  std::int64_t index = 0;
  double squared = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    tree.nearest(points[i].data(), &index, &squared);
    support.seen_m[i] = static_cast<float>(std::sqrt(squared));
    // The distance to the mirrored scan is the mirrored point's distance to the scan (a
    // reflection keeps distances), so one tree serves both.
    const Eigen::Vector3d mirrored = mirrorInBox(points[i], box);
    tree.nearest(mirrored.data(), &index, &squared);
    support.mirror_m[i] = static_cast<float>(std::sqrt(squared));
  }
  return support;
}

}  // namespace lidar_completion

#pragma once
/// Point sets used by the ROS-free core: contiguous row-major xyz coordinates (metres in sensor
/// and robot frames, unit box length in the canonical car frame).

#include <Eigen/Core>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace lidar_completion {

/// A point cloud of double-precision points. Row i is point i.
using PointCloud = std::vector<Eigen::Vector3d>;

/// A non-owning view of `size` points stored as `xyz[3 * i + c]`.
template <typename Scalar>
struct CloudView {
  const Scalar* xyz = nullptr;
  std::size_t size = 0;

  const Scalar* point(std::size_t i) const { return xyz + 3 * i; }
};

/// A view of a PointCloud (Eigen::Vector3d is three contiguous doubles).
inline CloudView<double> view(const PointCloud& cloud) {
  return {cloud.empty() ? nullptr : cloud.front().data(), cloud.size()};
}

/// Thrown for input that a computation cannot use (empty, non-finite, mismatched sizes).
class InvalidInput : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Throws InvalidInput naming `what` when the view is empty or holds a NaN or infinity.
template <typename Scalar>
void requireFiniteNonEmpty(CloudView<Scalar> cloud, const std::string& what);

/// Axis-aligned bounding box of a non-empty cloud.
struct AxisAlignedBox {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
  Eigen::Vector3d extent() const { return max - min; }
};
AxisAlignedBox boundingBox(const PointCloud& cloud);

/// Centres the cloud on its bounding box and divides by the longest box side, so that clouds
/// of different scale and position can be compared. Throws InvalidInput on an empty or flat cloud.
PointCloud normalizeToUnitBox(const PointCloud& cloud);

}  // namespace lidar_completion

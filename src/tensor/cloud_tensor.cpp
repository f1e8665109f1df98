#include "lidar_completion/tensor/cloud_tensor.h"

#include <ATen/ATen.h>

namespace lidar_completion {

namespace {

template <typename Scalar>
void fill(const PointCloud& cloud, Scalar* out) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      out[3 * i + c] = static_cast<Scalar>(cloud[i][c]);
  }
}

}  // namespace

at::Tensor cloudToTensor(const PointCloud& cloud, bool single_precision) {
  // Filled in the target dtype directly: the completer calls this per object.
  at::Tensor t = at::empty({1, static_cast<std::int64_t>(cloud.size()), 3},
                           single_precision ? at::kFloat : at::kDouble);
  if (single_precision)
    fill(cloud, t.data_ptr<float>());
  else
    fill(cloud, t.data_ptr<double>());
  return t;
}

PointCloud tensorToCloud(const at::Tensor& points) {
  at::Tensor t = points.detach().to(at::kDouble).contiguous();
  if (t.dim() == 3 && t.size(0) == 1)
    t = t[0];
  if (t.dim() != 2 || t.size(1) != 3) {
    throw InvalidInput("expected a [N, 3] or [1, N, 3] tensor, got " + c10::str(points.sizes()));
  }
  PointCloud cloud(static_cast<std::size_t>(t.size(0)));
  const double* data = t.data_ptr<double>();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    cloud[i] = {data[3 * i], data[3 * i + 1], data[3 * i + 2]};
  return cloud;
}

}  // namespace lidar_completion

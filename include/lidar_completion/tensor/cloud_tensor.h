#pragma once
/// The one home of PointCloud <-> tensor conversion, for every libtorch layer (losses, model,
/// train, tools). Canonical or sensor frame alike: the coordinates are copied as they are.

#include <ATen/core/Tensor.h>

#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

/// A cloud as a [1, N, 3] tensor: float64, or float32 (each coordinate rounded to nearest) when
/// `single_precision`.
at::Tensor cloudToTensor(const PointCloud& cloud, bool single_precision = false);
/// A [N, 3] or [1, N, 3] tensor of any floating dtype as a cloud (detached, copied). Throws
/// InvalidInput on another shape.
PointCloud tensorToCloud(const at::Tensor& points);

}  // namespace lidar_completion

#pragma once
/// A repulsion term for completion outputs (after PU-Net's, Yu et al., CVPR 2018, in a radius
/// form): Chamfer losses do not care how output points share the surface, and trained outputs
/// clump (docs/RESULTS.md: precision 0.65, recall 0.22); this pushes apart points closer than
/// `radius` and leaves points spaced `radius` or more untouched.

#include <ATen/core/Tensor.h>

#include "lidar_completion/core/point_cloud.h"  // InvalidInput

namespace lidar_completion {

/// pred: [B, K, 3] float32 or float64, CPU, finite. Returns a scalar of pred's dtype: the sum,
/// over every point i and each of its `neighbors` nearest other points j (of the same element)
/// closer than `radius`, of (radius - d_ij)^2, divided by B * K (per output point, so it grows
/// with clumping, not with K; a pair in each other's neighbours counts twice). The nearest
/// neighbours bound the cost where the output has collapsed (early training). Differentiable in
/// pred (neighbours found without gradient, on the core KD-tree). Throws InvalidInput on a bad
/// shape or non-finite points and std::invalid_argument on a radius outside (0, 1] or
/// neighbors outside [1, 64].
at::Tensor repulsionLoss(const at::Tensor& pred, double radius, int neighbors = 8);

}  // namespace lidar_completion

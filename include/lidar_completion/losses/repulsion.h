#pragma once
/// A repulsion term for completion outputs (after PU-Net's, Yu et al., CVPR 2018, in a radius
/// form): Chamfer losses do not care how output points share the surface, and trained outputs
/// clump (docs/RESULTS.md: precision 0.65, recall 0.22); this pushes apart points closer than
/// `radius` and leaves points spaced `radius` or more untouched.

#include <ATen/core/Tensor.h>

#include "lidar_completion/core/point_cloud.h"  // InvalidInput

namespace lidar_completion {

/// pred: [B, K, 3] float32 or float64, CPU, finite. Returns a scalar of pred's dtype:
/// sum over unordered pairs {i, j} of one element's points with d_ij < radius of
/// (radius - d_ij)^2, divided by B * K (per output point, so it grows with clumping, not with
/// K). Differentiable in pred (the pairs are found without gradient, on the core KD-tree).
/// Throws InvalidInput on a bad shape or non-finite points and std::invalid_argument on a
/// radius outside (0, 1].
at::Tensor repulsionLoss(const at::Tensor& pred, double radius);

}  // namespace lidar_completion

#pragma once
/// A training term for the wheels: completions draw a smooth low side where the truth has rims
/// and wheel-arch gaps, so the share of their points near the truth is lower in the truth's low
/// band than elsewhere (docs/RESULTS.md, "Measuring the wheels": 0.69 against 0.81 on dense
/// views). lowBandPrecisionLoss is the precision half of CD-L1 restricted to the predicted points
/// in that band (core/metrics.h lowBandTop: canonical y at most the truth's lowest + `band`);
/// lowBandChamferLoss adds the truth's band points' half; lowBandMissLoss pulls only the band's
/// clear misses (points farther than a margin from the truth), leaving its hits alone.

#include <ATen/core/Tensor.h>

#include "lidar_completion/losses/chamfer_torch.h"

namespace lidar_completion {

/// pred: [B, N, 3], gt: [B, M, 3] in the canonical frame (y up), float32 or float64, CPU,
/// finite. Returns a scalar of pred's dtype: the mean over the batch of each element's mean
/// distance (not squared) from its predicted points with y <= min(gt y) + band to their nearest
/// gt point; an element with no predicted point in the band adds 0. Differentiable in pred
/// (which points are in the band is not). Throws InvalidInput on bad tensors (nearestPairs) and
/// std::invalid_argument on a band outside (0, 1].
at::Tensor lowBandPrecisionLoss(const at::Tensor& pred, const at::Tensor& gt, double band,
                                const ChamferOptions& options = {});

/// Both halves of CD-L1 in the band: (the precision term above + the mean distance from the
/// truth's points in the band to their nearest predicted point) / 2, per element, then the
/// batch mean. The second half asks for the band to be drawn where the truth has it, so the
/// first cannot be lowered by drawing less there (session 35: the precision term alone did).
at::Tensor lowBandChamferLoss(const at::Tensor& pred, const at::Tensor& gt, double band,
                              const ChamferOptions& options = {});

/// The band's misses only: per element the mean over its predicted band points of
/// max(0, d - margin), d the distance to the nearest gt point, then the batch mean. The L1
/// precision half pulls every band point towards its nearest gt point with the same force, hits
/// included (session 35: alone it cost +2.04 CD-L1); here a point within `margin` of the truth
/// feels nothing. Training samples 4,096 of the 16,384 truth points, and a point on the surface
/// lies a median 0.009 (95th percentile 0.019) from the nearest of them, so a margin of 0.02
/// leaves the surface's points alone (session 37: weight 0.5 beside the two-sided term bought +0.02
/// band precision for +0.27 validation CD-L1; not shipped). Throws std::invalid_argument on a band
/// outside (0, 1] or a margin outside [0, 1); InvalidInput on bad tensors.
at::Tensor lowBandMissLoss(const at::Tensor& pred, const at::Tensor& gt, double band, double margin,
                           const ChamferOptions& options = {});

}  // namespace lidar_completion

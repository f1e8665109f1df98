#pragma once
/// The Chamfer loss family: CD-L1, CD-L2, HyperCD, InfoCD, DCD and weighted CD with the eight
/// densities of the paper (Landau first), plus the public-code variants. Definitions and the
/// reduction table: docs/LOSSES.md.
///
/// Every loss maps pred [B, N, 3] and gt [B, M, 3] (float32/float64, CPU) to a scalar tensor of
/// the same dtype; gradients reach pred (and gt when it requires grad).

#include <ATen/core/Tensor.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lidar_completion/losses/chamfer_torch.h"
#include "lidar_completion/losses/densities.h"

namespace lidar_completion {

/// mean or sum of the per-point terms inside each side; see the table in docs/LOSSES.md.
enum class Reduction { mean, sum };
std::string reductionName(Reduction reduction);
/// "mean" or "sum"; throws std::invalid_argument otherwise.
Reduction reductionFromName(const std::string& name);

/// A parameter value: numbers for all keys but `offset` (mode | zero).
using ParameterMap = std::map<std::string, std::string>;

class ChamferLoss {
 public:
  virtual ~ChamferLoss() = default;

  /// Two-sided loss, averaged (mean) or added (sum) over the batch.
  at::Tensor operator()(const at::Tensor& pred, const at::Tensor& gt,
                        const ChamferOptions& options = {}) const;
  /// The same from precomputed pairs (both directions).
  at::Tensor twoSided(const NearestPairs& pairs) const;
  /// One-sided loss from `from` [B, P, 3] to `to` [B, N, 3]: only the from -> to side, reduced
  /// by `reduction` over its points, never halved (used for the partial -> output term).
  at::Tensor oneSided(const at::Tensor& from, const at::Tensor& to,
                      const ChamferOptions& options = {}) const;

  const std::string& name() const { return name_; }
  Reduction reduction() const { return reduction_; }
  /// Every parameter of the loss with its value (defaults filled in), for logs and JSON.
  virtual ParameterMap parameters() const = 0;

 protected:
  ChamferLoss(std::string name, Reduction reduction)
      : name_(std::move(name)), reduction_(reduction) {}

  /// Everything a per-point term may need about one side of the pairs.
  struct Side {
    const at::Tensor& squared;    ///< [B, N] clamped squared distances, 0 on padding
    const at::Tensor& mask;       ///< [B, N] 1 real, 0 padding
    const at::Tensor& counts;     ///< [B] real points per element
    const at::Tensor& index;      ///< [B, N] nearest partner in the other set
    std::int64_t partner_points;  ///< size of the other set's point dimension
  };
  /// The per-point term g of one side, [B, N]; values on padding are masked out afterwards.
  virtual at::Tensor pointTerm(const Side& side) const = 0;
  /// Whether the two sides are halved (for this reduction) in the loss's definition.
  virtual bool halvesSides(Reduction reduction) const = 0;

 private:
  at::Tensor reduceSide(const Side& side) const;  ///< [B]
  at::Tensor reduceBatch(const at::Tensor& per_element) const;

  std::string name_;
  Reduction reduction_;
};

/// Constructors of the individual losses (parameters validated; std::invalid_argument on error).
std::unique_ptr<ChamferLoss> makeChamferL1(Reduction reduction = Reduction::mean);
std::unique_ptr<ChamferLoss> makeChamferL2(Reduction reduction = Reduction::mean);
/// HyperCD: arccosh(1 + alpha d^2), written so its gradient stays finite down to d = 0.
std::unique_ptr<ChamferLoss> makeHyperCd(double alpha = 1.0, Reduction reduction = Reduction::mean);
/// HyperCD as the public code computes it: arccosh argument clamped at 1 + 1e-5.
std::unique_ptr<ChamferLoss> makeHyperCdReference(double alpha = 1.0,
                                                  Reduction reduction = Reduction::mean);
std::unique_ptr<ChamferLoss> makeInfoCd(double tau = 2.0, double lambda = 1e-7,
                                        Reduction reduction = Reduction::mean);
std::unique_ptr<ChamferLoss> makeDensityAwareCd(double alpha = 40.0, double lambda = 0.5,
                                                Reduction reduction = Reduction::mean);
/// Where a weighted CD evaluates its density: at mode + d (paper) or at d (public code).
enum class DensityOffset { mode, zero };
/// Weighted CD (paper Eq. 3): per point f(offset + d) d.
std::unique_ptr<ChamferLoss> makeWeightedCd(const WeightingFunction& weighting,
                                            DensityOffset offset = DensityOffset::mode,
                                            Reduction reduction = Reduction::mean);
/// Landau CD as the public code computes it: exp(-(d + e^-d)/2) (1 - e^-d).
std::unique_ptr<ChamferLoss> makeLandauReference(Reduction reduction = Reduction::mean);

}  // namespace lidar_completion

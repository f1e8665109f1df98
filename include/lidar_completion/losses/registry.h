#pragma once
/// Choosing a loss by name and parameters (CLI `--loss NAME --param key=value`, YAML), and the
/// multi-stage composition used in training.

#include <ATen/core/Tensor.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_completion/losses/losses.h"

namespace YAML {
class Node;
}

namespace lidar_completion {

/// An unknown loss name, parameter key or reduction, or a bad value; the message lists the
/// valid choices.
class InvalidLossSpec : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct LossSpec {
  std::string name = "landau";
  ParameterMap params;  ///< only keys the loss accepts; missing keys take the defaults
  Reduction reduction = Reduction::mean;
};

/// Every registered name: cd_l1 cd_l2 hyper_cd hyper_cd_reference info_cd dcd landau
/// landau_reference chi_squared extreme_value weibull log_logistic gamma logistic normal.
const std::vector<std::string>& lossNames();
/// The parameter keys a loss accepts with their default values.
ParameterMap defaultParameters(const std::string& name);

/// Builds the loss; throws InvalidLossSpec naming the valid names or keys.
std::unique_ptr<ChamferLoss> makeLoss(const LossSpec& spec);

/// Parses "key=value" strings into spec.params; throws InvalidLossSpec on a malformed string.
LossSpec parseLossSpec(const std::string& name, const std::vector<std::string>& key_values,
                       const std::string& reduction = "mean");

/// Reads {name: NAME, params: {key: value, ...}, reduction: mean|sum} (params and reduction
/// optional). Throws InvalidLossSpec on a missing name or a bad field.
LossSpec lossSpecFromYaml(const YAML::Node& node);

/// The training loss of a multi-stage network: sum_s w_s L(stage_s, FPS(gt, |stage_s|)) +
/// w_p L_one-sided(partial -> last stage). The gt of a stage with fewer points than gt is its
/// farthest point subset of that size; otherwise the full gt.
struct StageComposition {
  std::vector<double> stage_weights{1.0};
  double partial_weight = 0.0;  ///< 0 disables the partial -> output term
  double scale = 1.0;           ///< overall factor (the public code multiplies by 1e3)
  NearestNeighborConfig nearest_neighbor;
  void validate() const;
};

class MultiStageLoss {
 public:
  MultiStageLoss(std::shared_ptr<const ChamferLoss> loss, StageComposition composition);

  struct Terms {
    at::Tensor total;                ///< scalar, differentiable
    std::vector<at::Tensor> stages;  ///< per-stage loss (unweighted, unscaled)
    at::Tensor partial;              ///< one-sided term (undefined when disabled)
  };
  /// stages: one [B, N_s, 3] tensor per stage (coarse to fine); gt [B, M, 3];
  /// partial [B, P, 3] (may be undefined when partial_weight is 0).
  Terms operator()(const std::vector<at::Tensor>& stages, const at::Tensor& gt,
                   const at::Tensor& partial = {}) const;

 private:
  std::shared_ptr<const ChamferLoss> loss_;
  StageComposition composition_;
};

}  // namespace lidar_completion

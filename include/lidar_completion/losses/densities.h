#pragma once
/// The eight weighting densities of the paper's Table I, with Table II's parameters as defaults.
/// Formulas: docs/LOSSES.md.

#include <ATen/core/Tensor.h>

#include <string>
#include <vector>

namespace lidar_completion {

enum class Density {
  landau,
  chi_squared,
  extreme_value,
  weibull,
  log_logistic,
  gamma,
  logistic,
  normal,
};

/// All densities in Table I order of this package (Landau first).
const std::vector<Density>& allDensities();
std::string densityName(Density density);
/// Throws std::invalid_argument listing the valid names.
Density densityFromName(const std::string& name);

/// A density with its parameters. Only the parameters the density uses are read:
/// chi_squared k; extreme_value beta; weibull k, lambda; log_logistic alpha, beta;
/// gamma k (shape), theta (scale); logistic sigma; normal sigma; landau none.
struct WeightingFunction {
  Density density = Density::landau;
  double k = 0, lambda = 0, alpha = 0, beta = 0, sigma = 0, theta = 0;

  /// Table II's parameters for the density.
  static WeightingFunction defaults(Density density);
  /// Names of the parameters this density uses, in a fixed order.
  std::vector<std::string> parameterNames() const;
  double parameter(const std::string& name) const;
  void setParameter(const std::string& name, double value);
  /// Throws std::invalid_argument when a parameter is out of its domain (all must be > 0).
  void validate() const;
  /// The density's mode (Table I), where the paper starts evaluating it: f(mode + d).
  double mode() const;

  /// f(x) for x >= 0.
  double operator()(double x) const;
  /// f(x) elementwise, differentiable.
  at::Tensor operator()(const at::Tensor& x) const;
};

}  // namespace lidar_completion

#pragma once
/// Loss distillation via gradient matching (the paper's Alg. 1, Eq. 5): for each weighting
/// density, the parameters whose gradient weight z_W(d) best matches HyperCD's z_H(d) (both
/// rescaled by their maximum) under a reference distance distribution p(d).

#include <functional>
#include <string>
#include <vector>

#include "lidar_completion/losses/densities.h"

namespace lidar_completion {

/// HyperCD's gradient weight z_H(d) = 2 alpha d / sqrt((1 + alpha d^2)^2 - 1); sqrt(2 alpha) at 0.
double hyperCdGradientWeight(double d, double alpha);

/// How z_W(d) = f'(m + d) d + f(m + d) is computed.
enum class GradientWeightMethod {
  exact,               ///< f' by autograd
  density_only,        ///< the paper's approximation (1): z_W ~ f(m + d)
  forward_difference,  ///< the paper's approximation (2): f' ~ (f(m + d + delta) - f(m + d)) /
                       ///< delta
};
std::string methodName(GradientWeightMethod method);
GradientWeightMethod methodFromName(const std::string& name);

/// z_W on a grid of distances (offset = the density's mode, as in the paper).
std::vector<double> weightedGradientWeights(const WeightingFunction& w,
                                            const std::vector<double>& d,
                                            GradientWeightMethod method, double delta = 1e-4);

/// A reference distance distribution sampled on a grid: p[i] is the weight of d[i] (sums to 1).
struct DistanceDistribution {
  std::vector<double> d;
  std::vector<double> p;
  std::string source = "uniform";

  /// The paper's grid: d uniform in [d_min, d_max] with `step`, equal weights.
  static DistanceDistribution uniformGrid(double d_min = 0.0, double d_max = 0.01,
                                          double step = 2e-4);
  /// The paper's grid with p(d) interpolated linearly from a histogram CSV of `d,p` rows (a
  /// header line is allowed). Throws std::runtime_error naming the file and line on bad input.
  static DistanceDistribution fromHistogram(const std::string& csv_path, double d_min = 0.0,
                                            double d_max = 0.01, double step = 2e-4);
};

/// A trained model's nearest-neighbour distance histogram, the p(d) that distillation reads
/// (DistanceDistribution::fromHistogram): bins of 2e-4 from 0 to 0.05 (canonical-frame units),
/// p = the share of all distances added in each bin; distances beyond the last bin count in the
/// total and are reported in the file's comment line. `train` writes it as histogram.csv.
class DistanceHistogram {
 public:
  static constexpr double kBin = 2e-4;
  static constexpr double kMax = 0.05;
  DistanceHistogram();
  /// Adds distances given squared (as the nearest-neighbour engine returns them).
  void addSquared(const std::vector<double>& squared_distances);
  /// Writes `# comment`, `d,p` and one row per bin centre. Throws std::runtime_error naming the
  /// file when it cannot be written.
  void write(const std::string& csv_path) const;

 private:
  std::vector<double> counts_;
  double total_ = 0;
};

/// One parameter's search range, inclusive.
struct ParameterRange {
  std::string name;
  double min, max, step;
  std::vector<double> values() const;
};

struct DistillationConfig {
  double hyper_alpha = 1.0;
  GradientWeightMethod method = GradientWeightMethod::exact;
  double delta = 1e-4;  ///< forward-difference step
  /// Densities to search, default all eight.
  std::vector<Density> densities;
  /// Search ranges per density; a density without an entry uses defaultSearchRanges().
  std::vector<std::pair<Density, std::vector<ParameterRange>>> ranges;
  void validate() const;
};

/// The grid this package searches for each density (documented in docs/LOSSES.md).
std::vector<ParameterRange> defaultSearchRanges(Density density);

struct DistillationResult {
  WeightingFunction best;
  double objective;            ///< sum_d p(d) |z_H / max z_H - z_W / max z_W|
  std::size_t candidates = 0;  ///< parameter combinations tried
  std::vector<double> z_w;     ///< rescaled z_W of the best parameters, on the grid
};

/// The objective of Eq. 5 for curves on the grid; infinity when z_W has no positive maximum.
double matchingObjective(const std::vector<double>& reference, const std::vector<double>& z_w,
                         const std::vector<double>& p);

/// Alg. 1 for every configured density, ranked by objective (best first). `reference` gives the
/// curve to match on the grid; empty means HyperCD's z_H with config.hyper_alpha.
std::vector<DistillationResult> distill(const DistanceDistribution& distribution,
                                        const DistillationConfig& config = {},
                                        std::vector<double> reference = {});

/// z_H on the grid, rescaled by its maximum.
std::vector<double> rescaledReference(const DistanceDistribution& distribution, double alpha);

}  // namespace lidar_completion

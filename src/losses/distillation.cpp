#include "lidar_completion/losses/distillation.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lidar_completion {

double hyperCdGradientWeight(double d, double alpha) {
  if (d <= 0)
    return std::sqrt(2 * alpha);
  // (1 + a d^2)^2 - 1 = a d^2 (2 + a d^2): avoids cancellation for small d.
  return 2 * alpha * d / std::sqrt(alpha * d * d * (2 + alpha * d * d));
}

std::string methodName(GradientWeightMethod method) {
  switch (method) {
    case GradientWeightMethod::exact:
      return "exact";
    case GradientWeightMethod::density_only:
      return "density_only";
    case GradientWeightMethod::forward_difference:
      return "forward_difference";
  }
  return "unknown";
}

GradientWeightMethod methodFromName(const std::string& name) {
  for (auto m : {GradientWeightMethod::exact, GradientWeightMethod::density_only,
                 GradientWeightMethod::forward_difference}) {
    if (methodName(m) == name)
      return m;
  }
  throw std::invalid_argument("unknown gradient-weight method '" + name +
                              "' (valid: exact, density_only, forward_difference)");
}

std::vector<double> weightedGradientWeights(const WeightingFunction& w,
                                            const std::vector<double>& d,
                                            GradientWeightMethod method, double delta) {
  const double m = w.mode();
  std::vector<double> z(d.size());
  switch (method) {
    case GradientWeightMethod::exact: {
      at::Tensor dt = torch::tensor(d, torch::kDouble);
      at::Tensor x = (dt + m).detach().requires_grad_(true);
      at::Tensor f = w(x);
      at::Tensor df = torch::autograd::grad({f.sum()}, {x})[0];
      at::Tensor zt = (df * dt + f).detach().contiguous();
      std::copy(zt.data_ptr<double>(), zt.data_ptr<double>() + d.size(), z.begin());
      break;
    }
    case GradientWeightMethod::density_only:
      for (std::size_t i = 0; i < d.size(); ++i)
        z[i] = w(m + d[i]);
      break;
    case GradientWeightMethod::forward_difference:
      for (std::size_t i = 0; i < d.size(); ++i) {
        const double f0 = w(m + d[i]);
        z[i] = (w(m + d[i] + delta) - f0) / delta * d[i] + f0;
      }
      break;
  }
  return z;
}

DistanceDistribution DistanceDistribution::uniformGrid(double d_min, double d_max, double step) {
  if (!(step > 0) || !(d_max > d_min) || d_min < 0) {
    throw std::invalid_argument("distance grid: need 0 <= d_min < d_max and step > 0");
  }
  DistanceDistribution dist;
  const auto count = static_cast<std::size_t>(std::floor((d_max - d_min) / step + 1e-9)) + 1;
  for (std::size_t i = 0; i < count; ++i)
    dist.d.push_back(d_min + step * static_cast<double>(i));
  dist.p.assign(count, 1.0 / static_cast<double>(count));
  return dist;
}

DistanceHistogram::DistanceHistogram() : counts_(static_cast<std::size_t>(kMax / kBin), 0.0) {}

void DistanceHistogram::addSquared(const std::vector<double>& squared_distances) {
  for (const double d2 : squared_distances) {
    const auto k = static_cast<std::size_t>(std::sqrt(d2) / kBin);
    if (k < counts_.size())
      counts_[k] += 1;
    total_ += 1;
  }
}

void DistanceHistogram::write(const std::string& csv_path) const {
  std::ofstream hist(csv_path);
  if (!hist)
    throw std::runtime_error(csv_path + ": cannot write the histogram");
  double inside = 0;
  for (const double c : counts_)
    inside += c;
  hist << "# nearest-neighbour distances of the trained model on training views, both directions; "
          "share beyond "
       << kMax << ": " << (total_ > 0 ? 1.0 - inside / total_ : 0.0) << "\n";
  hist << "d,p\n" << std::setprecision(8);
  for (std::size_t k = 0; k < counts_.size(); ++k) {
    hist << (static_cast<double>(k) + 0.5) * kBin << ',' << counts_[k] / std::max(1.0, total_)
         << '\n';
  }
  if (!hist)
    throw std::runtime_error(csv_path + ": cannot write the histogram");
}

DistanceDistribution DistanceDistribution::fromHistogram(const std::string& csv_path, double d_min,
                                                         double d_max, double step) {
  std::ifstream in(csv_path);
  if (!in)
    throw std::runtime_error(csv_path + ": cannot open the histogram file");
  std::vector<double> hd, hp;
  std::string line;
  bool header_seen = false;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    if (line.empty() || line[0] == '#')
      continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double d, p;
    if (!(fields >> d >> p)) {
      if (hd.empty() && !header_seen) {  // a header line such as "d,p" before the first row
        header_seen = true;
        continue;
      }
      throw std::runtime_error(csv_path + ":" + std::to_string(line_number) +
                               ": expected two numbers 'd,p'");
    }
    if (!std::isfinite(d) || !std::isfinite(p) || p < 0 || d < 0) {
      throw std::runtime_error(csv_path + ":" + std::to_string(line_number) +
                               ": d and p must be finite and >= 0");
    }
    if (!hd.empty() && d <= hd.back()) {
      throw std::runtime_error(csv_path + ":" + std::to_string(line_number) +
                               ": d must increase from row to row");
    }
    hd.push_back(d);
    hp.push_back(p);
  }
  if (hd.size() < 2)
    throw std::runtime_error(csv_path + ": need at least two 'd,p' rows");
  DistanceDistribution dist = uniformGrid(d_min, d_max, step);
  double total = 0;
  for (std::size_t i = 0; i < dist.d.size(); ++i) {
    const double x = dist.d[i];
    double p = 0;
    if (x <= hd.front()) {
      p = hp.front();
    } else if (x >= hd.back()) {
      p = hp.back();
    } else {
      const auto hi =
          static_cast<std::size_t>(std::upper_bound(hd.begin(), hd.end(), x) - hd.begin());
      const double t = (x - hd[hi - 1]) / (hd[hi] - hd[hi - 1]);
      p = (1 - t) * hp[hi - 1] + t * hp[hi];
    }
    dist.p[i] = p;
    total += p;
  }
  if (!(total > 0))
    throw std::runtime_error(csv_path + ": p is zero over the whole grid");
  for (double& p : dist.p)
    p /= total;
  dist.source = csv_path;
  return dist;
}

std::vector<double> ParameterRange::values() const {
  std::vector<double> v;
  const auto count = static_cast<std::size_t>(std::floor((max - min) / step + 1e-9)) + 1;
  for (std::size_t i = 0; i < count; ++i)
    v.push_back(min + step * static_cast<double>(i));
  return v;
}

void DistillationConfig::validate() const {
  if (!(hyper_alpha > 0))
    throw std::invalid_argument("distill: alpha must be > 0");
  if (!(delta > 0))
    throw std::invalid_argument("distill: delta must be > 0");
  for (const auto& [density, rs] : ranges) {
    for (const auto& r : rs) {
      if (!(r.step > 0) || r.max < r.min || !(r.min > 0)) {
        throw std::invalid_argument("distill: range of " + densityName(density) + "." + r.name +
                                    " needs 0 < min <= max and step > 0");
      }
    }
  }
}

std::vector<ParameterRange> defaultSearchRanges(Density density) {
  switch (density) {
    case Density::landau:
      return {};
    case Density::chi_squared:
      return {{"k", 1.0, 10.0, 0.1}};
    case Density::extreme_value:
      return {{"beta", 0.1, 5.0, 0.05}};
    case Density::weibull:
      return {{"k", 1.1, 5.0, 0.1}, {"lambda", 0.5, 10.0, 0.25}};
    case Density::log_logistic:
      return {{"alpha", 0.5, 10.0, 0.25}, {"beta", 1.1, 5.0, 0.1}};
    case Density::gamma:
      return {{"k", 1.0, 5.0, 0.1}, {"theta", 0.25, 10.0, 0.25}};
    case Density::logistic:
      return {{"sigma", 0.1, 5.0, 0.05}};
    case Density::normal:
      return {{"sigma", 0.1, 5.0, 0.05}};
  }
  return {};
}

double matchingObjective(const std::vector<double>& reference, const std::vector<double>& z_w,
                         const std::vector<double>& p) {
  double max_w = -std::numeric_limits<double>::infinity();
  for (double z : z_w) {
    if (!std::isfinite(z))
      return std::numeric_limits<double>::infinity();
    max_w = std::max(max_w, z);
  }
  if (!(max_w > 0))
    return std::numeric_limits<double>::infinity();
  double objective = 0;
  for (std::size_t i = 0; i < z_w.size(); ++i)
    objective += p[i] * std::abs(reference[i] - z_w[i] / max_w);
  return objective;
}

std::vector<double> rescaledReference(const DistanceDistribution& distribution, double alpha) {
  std::vector<double> z;
  for (double d : distribution.d)
    z.push_back(hyperCdGradientWeight(d, alpha));
  const double max_z = *std::max_element(z.begin(), z.end());
  for (double& v : z)
    v /= max_z;
  return z;
}

std::vector<DistillationResult> distill(const DistanceDistribution& distribution,
                                        const DistillationConfig& config,
                                        std::vector<double> reference) {
  config.validate();
  if (distribution.d.empty() || distribution.d.size() != distribution.p.size()) {
    throw std::invalid_argument("distill: distance grid and probabilities differ in size");
  }
  if (reference.empty())
    reference = rescaledReference(distribution, config.hyper_alpha);
  if (reference.size() != distribution.d.size()) {
    throw std::invalid_argument("distill: reference curve and grid differ in size");
  }
  const std::vector<Density> densities =
      config.densities.empty() ? allDensities() : config.densities;
  std::vector<DistillationResult> results;
  for (Density density : densities) {
    std::vector<ParameterRange> ranges = defaultSearchRanges(density);
    for (const auto& [d, rs] : config.ranges) {
      if (d == density)
        ranges = rs;
    }
    // Enumerate the Cartesian product of the parameter ranges.
    std::vector<std::vector<double>> axes;
    for (const auto& r : ranges)
      axes.push_back(r.values());
    std::vector<std::size_t> at(axes.size(), 0);
    DistillationResult best{
        WeightingFunction::defaults(density), std::numeric_limits<double>::infinity(), 0, {}};
    for (bool more = true; more;) {
      WeightingFunction w = WeightingFunction::defaults(density);
      for (std::size_t a = 0; a < axes.size(); ++a)
        w.setParameter(ranges[a].name, axes[a][at[a]]);
      const std::vector<double> z =
          weightedGradientWeights(w, distribution.d, config.method, config.delta);
      const double objective = matchingObjective(reference, z, distribution.p);
      ++best.candidates;
      if (objective < best.objective) {
        best.best = w;
        best.objective = objective;
        const double max_z = *std::max_element(z.begin(), z.end());
        best.z_w.clear();
        for (double v : z)
          best.z_w.push_back(v / max_z);
      }
      more = false;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        if (++at[a] < axes[a].size()) {
          more = true;
          break;
        }
        at[a] = 0;
      }
    }
    results.push_back(std::move(best));
  }
  std::stable_sort(results.begin(), results.end(),
                   [](const auto& a, const auto& b) { return a.objective < b.objective; });
  return results;
}

}  // namespace lidar_completion

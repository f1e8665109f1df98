#include "lidar_completion/losses/densities.h"

#include <torch/torch.h>

#include <cmath>
#include <stdexcept>

namespace lidar_completion {
namespace {

// One formula serves both double and Tensor arguments.
inline double expOf(double x) {
  return std::exp(x);
}
inline double powOf(double x, double e) {
  return std::pow(x, e);
}
inline at::Tensor expOf(const at::Tensor& x) {
  return at::exp(x);
}
inline at::Tensor powOf(const at::Tensor& x, double e) {
  return at::pow(x, e);
}

constexpr double kInvSqrtTwoPi = 0.39894228040143267794;

template <typename T>
T evaluate(const WeightingFunction& w, const T& x) {
  switch (w.density) {
    case Density::landau:
      return kInvSqrtTwoPi * expOf(-0.5 * (x + expOf(-x)));
    case Density::chi_squared: {
      const double norm = 1.0 / (std::pow(2.0, w.k / 2) * std::tgamma(w.k / 2));
      return norm * powOf(x, w.k / 2 - 1) * expOf(-0.5 * x);
    }
    case Density::extreme_value: {
      const T z = x / w.beta;
      return (1.0 / w.beta) * expOf(-(z + expOf(-z)));
    }
    case Density::weibull: {
      const T u = x / w.lambda;
      return (w.k / w.lambda) * powOf(u, w.k - 1) * expOf(-powOf(u, w.k));
    }
    case Density::log_logistic: {
      const T u = x / w.alpha;
      const T denom = 1.0 + powOf(u, w.beta);
      return (w.beta / w.alpha) * powOf(u, w.beta - 1) / (denom * denom);
    }
    case Density::gamma: {
      const double norm = 1.0 / (std::tgamma(w.k) * std::pow(w.theta, w.k));
      return norm * powOf(x, w.k - 1) * expOf(-x / w.theta);
    }
    case Density::logistic: {
      const T e = expOf(-x / w.sigma);
      const T denom = 1.0 + e;
      return e / (w.sigma * denom * denom);
    }
    case Density::normal:
      return (kInvSqrtTwoPi / w.sigma) * expOf(-(x * x) / (2 * w.sigma * w.sigma));
  }
  throw std::logic_error("unknown density");
}

}  // namespace

const std::vector<Density>& allDensities() {
  static const std::vector<Density> all{
      Density::landau,       Density::chi_squared, Density::extreme_value, Density::weibull,
      Density::log_logistic, Density::gamma,       Density::logistic,      Density::normal};
  return all;
}

std::string densityName(Density density) {
  switch (density) {
    case Density::landau:
      return "landau";
    case Density::chi_squared:
      return "chi_squared";
    case Density::extreme_value:
      return "extreme_value";
    case Density::weibull:
      return "weibull";
    case Density::log_logistic:
      return "log_logistic";
    case Density::gamma:
      return "gamma";
    case Density::logistic:
      return "logistic";
    case Density::normal:
      return "normal";
  }
  return "unknown";
}

Density densityFromName(const std::string& name) {
  std::string valid;
  for (Density d : allDensities()) {
    if (densityName(d) == name)
      return d;
    valid += (valid.empty() ? "" : ", ") + densityName(d);
  }
  throw std::invalid_argument("unknown density '" + name + "' (valid: " + valid + ")");
}

WeightingFunction WeightingFunction::defaults(Density density) {
  WeightingFunction w;
  w.density = density;
  switch (density) {
    case Density::landau:
      break;
    case Density::chi_squared:
      w.k = 3;
      break;
    case Density::extreme_value:
      w.beta = 1.4;
      break;
    case Density::weibull:
      w.k = 2;
      w.lambda = 5;
      break;
    case Density::log_logistic:
      w.alpha = 5;
      w.beta = 2;
      break;
    case Density::gamma:
      w.k = 2;
      w.theta = 2.5;
      break;
    case Density::logistic:
      w.sigma = 1;
      break;
    case Density::normal:
      w.sigma = 1.4;
      break;
  }
  return w;
}

std::vector<std::string> WeightingFunction::parameterNames() const {
  switch (density) {
    case Density::landau:
      return {};
    case Density::chi_squared:
      return {"k"};
    case Density::extreme_value:
      return {"beta"};
    case Density::weibull:
      return {"k", "lambda"};
    case Density::log_logistic:
      return {"alpha", "beta"};
    case Density::gamma:
      return {"k", "theta"};
    case Density::logistic:
      return {"sigma"};
    case Density::normal:
      return {"sigma"};
  }
  return {};
}

double WeightingFunction::parameter(const std::string& name) const {
  if (name == "k")
    return k;
  if (name == "lambda")
    return lambda;
  if (name == "alpha")
    return alpha;
  if (name == "beta")
    return beta;
  if (name == "sigma")
    return sigma;
  if (name == "theta")
    return theta;
  throw std::invalid_argument("unknown density parameter '" + name + "'");
}

void WeightingFunction::setParameter(const std::string& name, double value) {
  if (name == "k")
    k = value;
  else if (name == "lambda")
    lambda = value;
  else if (name == "alpha")
    alpha = value;
  else if (name == "beta")
    beta = value;
  else if (name == "sigma")
    sigma = value;
  else if (name == "theta")
    theta = value;
  else
    throw std::invalid_argument("unknown density parameter '" + name + "'");
}

void WeightingFunction::validate() const {
  for (const auto& name : parameterNames()) {
    const double v = parameter(name);
    if (!(v > 0) || !std::isfinite(v)) {
      throw std::invalid_argument(densityName(density) + ": parameter " + name +
                                  " must be a finite number > 0, got " + std::to_string(v));
    }
  }
}

double WeightingFunction::mode() const {
  switch (density) {
    case Density::chi_squared:
      return std::max(k - 2, 0.0);
    case Density::weibull:
      return k > 1 ? lambda * std::pow((k - 1) / k, 1 / k) : 0.0;
    case Density::log_logistic:
      return beta > 1 ? alpha * std::pow((beta - 1) / (beta + 1), 1 / beta) : 0.0;
    case Density::gamma:
      return k >= 1 ? (k - 1) * theta : 0.0;
    default:
      return 0.0;
  }
}

double WeightingFunction::operator()(double x) const {
  return evaluate(*this, x);
}
at::Tensor WeightingFunction::operator()(const at::Tensor& x) const {
  return evaluate(*this, x);
}

}  // namespace lidar_completion

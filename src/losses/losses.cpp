#include "lidar_completion/losses/losses.h"

#include <torch/torch.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lidar_completion {
namespace {

std::string number(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

void requirePositive(double v, const std::string& what) {
  if (!(v > 0) || !std::isfinite(v)) {
    throw std::invalid_argument(what + " must be a finite number > 0, got " + number(v));
  }
}

at::Tensor distanceOf(const at::Tensor& squared) {
  return squared.sqrt();
}

class ChamferL1 : public ChamferLoss {
 public:
  explicit ChamferL1(Reduction r) : ChamferLoss("cd_l1", r) {}
  ParameterMap parameters() const override { return {}; }

 protected:
  at::Tensor pointTerm(const Side& s) const override { return distanceOf(s.squared); }
  bool halvesSides(Reduction) const override { return true; }
};

class ChamferL2 : public ChamferLoss {
 public:
  explicit ChamferL2(Reduction r) : ChamferLoss("cd_l2", r) {}
  ParameterMap parameters() const override { return {}; }

 protected:
  at::Tensor pointTerm(const Side& s) const override { return s.squared; }
  bool halvesSides(Reduction) const override { return false; }
};

class HyperCd : public ChamferLoss {
 public:
  HyperCd(double alpha, bool clamped, Reduction r)
      : ChamferLoss(clamped ? "hyper_cd_reference" : "hyper_cd", r),
        alpha_(alpha),
        clamped_(clamped) {
    requirePositive(alpha, name() + ": alpha");
  }
  ParameterMap parameters() const override { return {{"alpha", number(alpha_)}}; }

 protected:
  at::Tensor pointTerm(const Side& s) const override {
    if (clamped_)
      return at::acosh((1.0 + alpha_ * s.squared).clamp_min(1.0 + 1e-5));
    // arccosh(1 + t) = log(1 + t + sqrt(t (2 + t))) with t = alpha d^2, and
    // sqrt(t (2 + t)) = d sqrt(alpha (2 + t)): smooth in d, derivative sqrt(2 alpha) at d = 0.
    const at::Tensor d = distanceOf(s.squared);
    const at::Tensor t = alpha_ * s.squared;
    return at::log1p(t + d * (alpha_ * (2.0 + t)).sqrt());
  }
  bool halvesSides(Reduction) const override { return false; }

 private:
  double alpha_;
  bool clamped_;
};

class InfoCd : public ChamferLoss {
 public:
  InfoCd(double tau, double lambda, Reduction r)
      : ChamferLoss("info_cd", r), tau_(tau), lambda_(lambda) {
    requirePositive(tau, "info_cd: tau");
    if (!(lambda >= 0) || !std::isfinite(lambda)) {
      throw std::invalid_argument("info_cd: lambda must be a finite number >= 0, got " +
                                  number(lambda));
    }
  }
  ParameterMap parameters() const override {
    return {{"tau", number(tau_)}, {"lambda", number(lambda_)}};
  }

 protected:
  at::Tensor pointTerm(const Side& s) const override {
    // -log(e^{-d_i/tau} / (sum_j (e^{-d_j/tau} + 1e-7))^lambda), the sum over this side's points.
    const at::Tensor d = distanceOf(s.squared);
    const at::Tensor partition = ((at::exp(-d / tau_) + 1e-7) * s.mask).sum(1, true);
    return d / tau_ + lambda_ * at::log(partition);
  }
  bool halvesSides(Reduction) const override { return true; }

 private:
  double tau_, lambda_;
};

class DensityAwareCd : public ChamferLoss {
 public:
  DensityAwareCd(double alpha, double lambda, Reduction r)
      : ChamferLoss("dcd", r), alpha_(alpha), lambda_(lambda) {
    requirePositive(alpha, "dcd: alpha");
    if (!(lambda >= 0) || !std::isfinite(lambda)) {
      throw std::invalid_argument("dcd: lambda must be a finite number >= 0, got " +
                                  number(lambda));
    }
  }
  ParameterMap parameters() const override {
    return {{"alpha", number(alpha_)}, {"lambda", number(lambda_)}};
  }

 protected:
  at::Tensor pointTerm(const Side& s) const override {
    // n_j: how many points of this side share x_j's nearest partner (a count, no gradient).
    at::Tensor n;
    {
      at::NoGradGuard no_grad;
      const at::Tensor hits = torch::zeros({s.index.size(0), s.partner_points}, s.mask.options());
      n = hits.scatter_add(1, s.index, s.mask).gather(1, s.index).clamp_min(1.0);
    }
    return 1.0 - at::pow(n, -lambda_) * at::exp(-alpha_ * s.squared);
  }
  bool halvesSides(Reduction) const override { return true; }

 private:
  double alpha_, lambda_;
};

class WeightedCd : public ChamferLoss {
 public:
  WeightedCd(const WeightingFunction& w, DensityOffset offset, Reduction r)
      : ChamferLoss(densityName(w.density), r), weighting_(w), offset_(offset) {
    weighting_.validate();
    shift_ = offset == DensityOffset::mode ? weighting_.mode() : 0.0;
  }
  ParameterMap parameters() const override {
    ParameterMap p;
    for (const auto& key : weighting_.parameterNames())
      p[key] = number(weighting_.parameter(key));
    p["offset"] = offset_ == DensityOffset::mode ? "mode" : "zero";
    return p;
  }

 protected:
  at::Tensor pointTerm(const Side& s) const override {
    const at::Tensor d = distanceOf(s.squared);
    return weighting_(d + shift_) * d;  // the weight is not detached, as in the paper's code
  }
  bool halvesSides(Reduction r) const override { return r == Reduction::sum; }

 private:
  WeightingFunction weighting_;
  DensityOffset offset_;
  double shift_ = 0;
};

class LandauReference : public ChamferLoss {
 public:
  explicit LandauReference(Reduction r) : ChamferLoss("landau_reference", r) {}
  ParameterMap parameters() const override { return {}; }

 protected:
  at::Tensor pointTerm(const Side& s) const override {
    const at::Tensor d = distanceOf(s.squared);
    const at::Tensor e = at::exp(-d);
    return at::exp(-0.5 * (d + e)) * (1.0 - e);
  }
  bool halvesSides(Reduction r) const override { return r == Reduction::sum; }
};

}  // namespace

std::string reductionName(Reduction reduction) {
  return reduction == Reduction::mean ? "mean" : "sum";
}

Reduction reductionFromName(const std::string& name) {
  if (name == "mean")
    return Reduction::mean;
  if (name == "sum")
    return Reduction::sum;
  throw std::invalid_argument("unknown reduction '" + name + "' (valid: mean, sum)");
}

at::Tensor ChamferLoss::reduceSide(const Side& side) const {
  const at::Tensor summed = (pointTerm(side) * side.mask).sum(1);
  return reduction_ == Reduction::mean ? summed / side.counts : summed;
}

at::Tensor ChamferLoss::reduceBatch(const at::Tensor& per_element) const {
  return reduction_ == Reduction::mean ? per_element.mean() : per_element.sum();
}

at::Tensor ChamferLoss::twoSided(const NearestPairs& p) const {
  if (!p.gt_to_pred_squared.defined()) {
    throw std::invalid_argument(name_ + ": two-sided loss needs pairs in both directions");
  }
  const at::Tensor x = reduceSide(
      {p.pred_to_gt_squared, p.pred_mask, p.pred_counts, p.pred_to_gt_index, p.gt_mask.size(1)});
  const at::Tensor y = reduceSide(
      {p.gt_to_pred_squared, p.gt_mask, p.gt_counts, p.gt_to_pred_index, p.pred_mask.size(1)});
  at::Tensor per_element = x + y;
  if (halvesSides(reduction_))
    per_element = 0.5 * per_element;
  return reduceBatch(per_element);
}

at::Tensor ChamferLoss::operator()(const at::Tensor& pred, const at::Tensor& gt,
                                   const ChamferOptions& options) const {
  ChamferOptions both = options;
  both.both_directions = true;
  return twoSided(nearestPairs(pred, gt, both));
}

at::Tensor ChamferLoss::oneSided(const at::Tensor& from, const at::Tensor& to,
                                 const ChamferOptions& options) const {
  ChamferOptions one = options;
  one.both_directions = false;
  const NearestPairs p = nearestPairs(from, to, one);
  return reduceBatch(reduceSide(
      {p.pred_to_gt_squared, p.pred_mask, p.pred_counts, p.pred_to_gt_index, to.size(1)}));
}

std::unique_ptr<ChamferLoss> makeChamferL1(Reduction r) {
  return std::make_unique<ChamferL1>(r);
}
std::unique_ptr<ChamferLoss> makeChamferL2(Reduction r) {
  return std::make_unique<ChamferL2>(r);
}
std::unique_ptr<ChamferLoss> makeHyperCd(double alpha, Reduction r) {
  return std::make_unique<HyperCd>(alpha, false, r);
}
std::unique_ptr<ChamferLoss> makeHyperCdReference(double alpha, Reduction r) {
  return std::make_unique<HyperCd>(alpha, true, r);
}
std::unique_ptr<ChamferLoss> makeInfoCd(double tau, double lambda, Reduction r) {
  return std::make_unique<InfoCd>(tau, lambda, r);
}
std::unique_ptr<ChamferLoss> makeDensityAwareCd(double alpha, double lambda, Reduction r) {
  return std::make_unique<DensityAwareCd>(alpha, lambda, r);
}
std::unique_ptr<ChamferLoss> makeWeightedCd(const WeightingFunction& w, DensityOffset offset,
                                            Reduction r) {
  return std::make_unique<WeightedCd>(w, offset, r);
}
std::unique_ptr<ChamferLoss> makeLandauReference(Reduction r) {
  return std::make_unique<LandauReference>(r);
}

}  // namespace lidar_completion

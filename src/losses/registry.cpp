#include "lidar_completion/losses/registry.h"

#include <torch/torch.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <optional>

#include "lidar_completion/core/parse_number.h"

namespace lidar_completion {
namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items)
    out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::vector<std::string> keysOf(const ParameterMap& map) {
  std::vector<std::string> keys;
  for (const auto& kv : map)
    keys.push_back(kv.first);
  return keys;
}

double parseNumber(const std::string& loss, const std::string& key, const std::string& text) {
  const std::optional<double> value = parseWholeNumber(text);
  if (!value || !std::isfinite(*value)) {
    throw InvalidLossSpec(loss + ": parameter " + key + " must be a number, got '" + text + "'");
  }
  return *value;
}

bool isDensity(const std::string& name) {
  for (Density d : allDensities()) {
    if (densityName(d) == name)
      return true;
  }
  return false;
}

}  // namespace

const std::vector<std::string>& lossNames() {
  static const std::vector<std::string> names{
      "cd_l1",       "cd_l2",         "hyper_cd", "hyper_cd_reference",
      "info_cd",     "dcd",           "landau",   "landau_reference",
      "chi_squared", "extreme_value", "weibull",  "log_logistic",
      "gamma",       "logistic",      "normal"};
  return names;
}

ParameterMap defaultParameters(const std::string& name) {
  if (name == "cd_l1" || name == "cd_l2" || name == "landau_reference")
    return {};
  if (name == "hyper_cd" || name == "hyper_cd_reference")
    return {{"alpha", "1"}};
  if (name == "info_cd")
    return {{"tau", "2"}, {"lambda", "1e-07"}};
  if (name == "dcd")
    return {{"alpha", "40"}, {"lambda", "0.5"}};
  if (isDensity(name)) {
    return makeLoss({name, {}, Reduction::mean})->parameters();
  }
  throw InvalidLossSpec("unknown loss '" + name + "' (valid: " + join(lossNames()) + ")");
}

std::unique_ptr<ChamferLoss> makeLoss(const LossSpec& spec) {
  const std::string& name = spec.name;
  bool known = false;
  for (const auto& n : lossNames())
    known = known || n == name;
  if (!known) {
    throw InvalidLossSpec("unknown loss '" + name + "' (valid: " + join(lossNames()) + ")");
  }
  const Reduction r = spec.reduction;
  try {
    if (isDensity(name)) {
      WeightingFunction w = WeightingFunction::defaults(densityFromName(name));
      std::vector<std::string> valid = w.parameterNames();
      valid.push_back("offset");
      DensityOffset offset = DensityOffset::mode;
      for (const auto& [key, value] : spec.params) {
        if (key == "offset") {
          if (value == "mode")
            offset = DensityOffset::mode;
          else if (value == "zero")
            offset = DensityOffset::zero;
          else
            throw InvalidLossSpec(name + ": offset must be 'mode' or 'zero', got '" + value + "'");
        } else if (std::find(valid.begin(), valid.end(), key) != valid.end()) {
          w.setParameter(key, parseNumber(name, key, value));
        } else {
          throw InvalidLossSpec(name + ": unknown parameter '" + key + "' (valid: " + join(valid) +
                                ")");
        }
      }
      return makeWeightedCd(w, offset, r);
    }
    ParameterMap values = defaultParameters(name);
    for (const auto& [key, value] : spec.params) {
      if (!values.count(key)) {
        const auto valid = keysOf(values);
        throw InvalidLossSpec(name + ": unknown parameter '" + key + "' (valid: " +
                              (valid.empty() ? std::string("none") : join(valid)) + ")");
      }
      parseNumber(name, key, value);
      values[key] = value;
    }
    auto num = [&](const char* key) { return parseNumber(name, key, values.at(key)); };
    if (name == "cd_l1")
      return makeChamferL1(r);
    if (name == "cd_l2")
      return makeChamferL2(r);
    if (name == "hyper_cd")
      return makeHyperCd(num("alpha"), r);
    if (name == "hyper_cd_reference")
      return makeHyperCdReference(num("alpha"), r);
    if (name == "info_cd")
      return makeInfoCd(num("tau"), num("lambda"), r);
    if (name == "dcd")
      return makeDensityAwareCd(num("alpha"), num("lambda"), r);
    if (name == "landau_reference")
      return makeLandauReference(r);
  } catch (const InvalidLossSpec&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw InvalidLossSpec(e.what());
  }
  throw InvalidLossSpec("loss '" + name + "' is registered but has no constructor");
}

LossSpec parseLossSpec(const std::string& name, const std::vector<std::string>& key_values,
                       const std::string& reduction) {
  LossSpec spec;
  spec.name = name;
  try {
    spec.reduction = reductionFromName(reduction);
  } catch (const std::invalid_argument& e) {
    throw InvalidLossSpec(e.what());
  }
  for (const auto& kv : key_values) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size()) {
      throw InvalidLossSpec("parameter '" + kv + "' must be written key=value");
    }
    spec.params[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  makeLoss(spec);  // validates name, keys and values now, with the full message
  return spec;
}

LossSpec lossSpecFromYaml(const YAML::Node& node) {
  if (!node || !node.IsMap() || !node["name"]) {
    throw InvalidLossSpec("loss: expected a map with 'name' (valid names: " + join(lossNames()) +
                          ")");
  }
  LossSpec spec;
  try {
    spec.name = node["name"].as<std::string>();
    if (node["reduction"])
      spec.reduction = reductionFromName(node["reduction"].as<std::string>());
    if (node["params"]) {
      if (!node["params"].IsMap())
        throw InvalidLossSpec("loss: 'params' must be a map");
      for (const auto& kv : node["params"]) {
        spec.params[kv.first.as<std::string>()] = kv.second.as<std::string>();
      }
    }
  } catch (const YAML::Exception& e) {
    throw InvalidLossSpec(std::string("loss: ") + e.what());
  } catch (const InvalidLossSpec&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw InvalidLossSpec(std::string("loss: ") + e.what());
  }
  makeLoss(spec);
  return spec;
}

void StageComposition::validate() const {
  if (stage_weights.empty())
    throw std::invalid_argument("stage_weights: at least one stage");
  for (double w : stage_weights) {
    if (!(w >= 0) || !std::isfinite(w))
      throw std::invalid_argument("stage_weights must be >= 0");
  }
  if (!(partial_weight >= 0) || !std::isfinite(partial_weight)) {
    throw std::invalid_argument("partial_weight must be >= 0");
  }
  if (!(scale > 0) || !std::isfinite(scale))
    throw std::invalid_argument("scale must be > 0");
  nearest_neighbor.validate();
}

MultiStageLoss::MultiStageLoss(std::shared_ptr<const ChamferLoss> loss,
                               StageComposition composition)
    : loss_(std::move(loss)), composition_(std::move(composition)) {
  if (!loss_)
    throw std::invalid_argument("MultiStageLoss: no loss");
  composition_.validate();
}

MultiStageLoss::Terms MultiStageLoss::operator()(const std::vector<at::Tensor>& stages,
                                                 const at::Tensor& gt,
                                                 const at::Tensor& partial) const {
  if (stages.size() != composition_.stage_weights.size()) {
    throw std::invalid_argument("MultiStageLoss: " + std::to_string(stages.size()) +
                                " stage outputs for " +
                                std::to_string(composition_.stage_weights.size()) + " weights");
  }
  ChamferOptions options;
  options.nearest_neighbor = composition_.nearest_neighbor;
  Terms terms;
  at::Tensor total = torch::zeros({}, gt.options().requires_grad(false));
  for (std::size_t s = 0; s < stages.size(); ++s) {
    const std::int64_t n = stages[s].size(1);
    const at::Tensor target = n < gt.size(1) ? farthestPointSubset(gt, n) : gt;
    terms.stages.push_back((*loss_)(stages[s], target, options));
    total = total + composition_.stage_weights[s] * terms.stages.back();
  }
  if (composition_.partial_weight > 0) {
    if (!partial.defined())
      throw std::invalid_argument("MultiStageLoss: partial input needed");
    terms.partial = loss_->oneSided(partial, stages.back(), options);
    total = total + composition_.partial_weight * terms.partial;
  }
  terms.total = composition_.scale * total;
  return terms;
}

}  // namespace lidar_completion

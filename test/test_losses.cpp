// Every loss against an independent brute-force double-precision reference, gradients by
// finite differences, edge cases, the registry and the multi-stage composition.
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>

#include "lidar_completion/losses/registry.h"
#include "lidar_completion/tensor/cloud_tensor.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

using test::randomCloud;
using test::testSeed;

// ---- the reference: O(NM) search and the formulas of docs/LOSSES.md, written out again ----

struct Side {
  std::vector<double> d2;        // clamped squared distance
  std::vector<std::int64_t> nn;  // nearest partner
};

Side side(const PointCloud& from, const PointCloud& to) {
  Side s;
  for (const auto& p : from) {
    double best = 1e300;
    std::int64_t best_k = 0;
    for (std::size_t k = 0; k < to.size(); ++k) {
      const double d = (p - to[k]).squaredNorm();
      if (d < best) {
        best = d;
        best_k = static_cast<std::int64_t>(k);
      }
    }
    s.d2.push_back(std::max(best, 1e-9));
    s.nn.push_back(best_k);
  }
  return s;
}

const double kPi = 3.14159265358979323846;

// Table II defaults written out as explicit functions (no code shared with the library).
std::map<std::string, std::pair<double, std::function<double(double)>>> referenceDensities() {
  return {
      {"landau",
       {0.0, [](double x) { return std::exp(-(x + std::exp(-x)) / 2) / std::sqrt(2 * kPi); }}},
      {"chi_squared",
       {1.0,
        [](double x) {
          return std::sqrt(x) * std::exp(-x / 2) / (std::pow(2, 1.5) * std::sqrt(kPi) / 2);
        }}},
      {"extreme_value",
       {0.0,
        [](double x) {
          const double z = x / 1.4;
          return std::exp(-(z + std::exp(-z))) / 1.4;
        }}},
      {"weibull",
       {5 * std::sqrt(0.5), [](double x) { return 0.4 * (x / 5) * std::exp(-(x / 5) * (x / 5)); }}},
      {"log_logistic",
       {5 / std::sqrt(3.0), [](double x) { return 0.08 * x / std::pow(1 + 0.04 * x * x, 2); }}},
      {"gamma", {2.5, [](double x) { return 0.16 * x * std::exp(-0.4 * x); }}},
      {"logistic", {0.0, [](double x) { return std::exp(-x) / std::pow(1 + std::exp(-x), 2); }}},
      {"normal",
       {0.0, [](double x) { return std::exp(-x * x / (2 * 1.96)) / (1.4 * std::sqrt(2 * kPi)); }}},
  };
}

/// Reference value of a loss with default parameters (offset=mode for densities).
double referenceLoss(const std::string& name, const PointCloud& x, const PointCloud& y,
                     Reduction reduction, bool zero_offset = false) {
  const Side sx = side(x, y), sy = side(y, x);
  auto term = [&](const Side& s, std::size_t partners) {
    std::vector<double> g;
    const auto dens = referenceDensities();
    double partition = 0;
    for (double d2 : s.d2)
      partition += std::exp(-std::sqrt(d2) / 2) + 1e-7;
    std::vector<double> counts(partners, 0);
    for (auto k : s.nn)
      counts[static_cast<std::size_t>(k)] += 1;
    for (std::size_t i = 0; i < s.d2.size(); ++i) {
      const double d2 = s.d2[i], d = std::sqrt(d2);
      if (name == "cd_l1")
        g.push_back(d);
      else if (name == "cd_l2")
        g.push_back(d2);
      else if (name == "hyper_cd")
        g.push_back(std::acosh(1 + d2));
      else if (name == "hyper_cd_reference")
        g.push_back(std::acosh(std::max(1 + d2, 1 + 1e-5)));
      else if (name == "info_cd")
        g.push_back(d / 2 + 1e-7 * std::log(partition));
      else if (name == "dcd")
        g.push_back(1 -
                    std::pow(counts[static_cast<std::size_t>(s.nn[i])], -0.5) * std::exp(-40 * d2));
      else if (name == "landau_reference")
        g.push_back(std::exp(-(d + std::exp(-d)) / 2) * (1 - std::exp(-d)));
      else {
        const auto& [mode, f] = dens.at(name);
        g.push_back(f((zero_offset ? 0.0 : mode) + d) * d);
      }
    }
    double sum = 0;
    for (double v : g)
      sum += v;
    return reduction == Reduction::mean ? sum / static_cast<double>(g.size()) : sum;
  };
  const double a = term(sx, y.size()), b = term(sy, x.size());
  const bool weighted = referenceDensities().count(name) || name == "landau_reference";
  bool halved;
  if (name == "cd_l1" || name == "info_cd" || name == "dcd")
    halved = true;
  else if (name == "cd_l2" || name == "hyper_cd" || name == "hyper_cd_reference")
    halved = false;
  else
    halved = weighted && reduction == Reduction::sum;
  return halved ? (a + b) / 2 : a + b;
}

// ---- helpers ------------------------------------------------------------------------------

torch::Tensor batchOf(const std::vector<PointCloud>& clouds) {
  std::vector<torch::Tensor> ts;
  for (const auto& c : clouds)
    ts.push_back(cloudToTensor(c)[0]);
  return torch::stack(ts);
}

double lossValue(const ChamferLoss& loss, const torch::Tensor& x, const torch::Tensor& y,
                 const ChamferOptions& options = {}) {
  return loss(x, y, options).item<double>();
}

class EveryLoss : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryLoss, MatchesBruteForceReferenceBothReductions) {
  const std::string name = GetParam();
  const auto seed = testSeed(100);
  LC_SEED_TRACE(seed);
  std::mt19937 rng(seed);
  for (Reduction r : {Reduction::mean, Reduction::sum}) {
    SCOPED_TRACE(reductionName(r));
    const auto loss = makeLoss({name, {}, r});
    for (int trial = 0; trial < 3; ++trial) {
      // Scales from sub-centimetre to metres, so every density's shape is exercised.
      const double scale = std::pow(10.0, trial - 2);
      const PointCloud x = randomCloud(rng, 37 + trial, scale), y = randomCloud(rng, 53, scale);
      const double expected = referenceLoss(name, x, y, r);
      const double got = lossValue(*loss, cloudToTensor(x), cloudToTensor(y));
      EXPECT_NEAR(got, expected, 1e-10 * std::max(1.0, std::abs(expected))) << "scale " << scale;
      const double got_float = lossValue(*loss, cloudToTensor(x, true), cloudToTensor(y, true));
      // The public code's clamped arccosh(1 + x) near x = 1e-5 loses digits in float32 (its
      // argument 1 + 1e-5 is itself rounded at 1e-7): a property of that formulation, which
      // the default hyper_cd avoids.
      const double float_tolerance = name == "hyper_cd_reference" ? 1e-2 : 2e-4;
      EXPECT_NEAR(got_float, expected, float_tolerance * std::max(1e-3, std::abs(expected)))
          << "float32, scale " << scale;
    }
  }
}

TEST_P(EveryLoss, HandMadeCloudsAndBatchReductions) {
  const std::string name = GetParam();
  // Hand-made: a unit square against a shifted, denser square.
  const PointCloud x{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const PointCloud y{{0.1, 0, 0}, {1, 0.2, 0}, {0, 1, 0.05}, {1, 1, 0}, {0.5, 0.5, 0}};
  const PointCloud x2{{0, 0, 0.3}, {0.2, 0.1, 0}, {0.7, 0.7, 0.7}, {1, 0, 0}};
  const PointCloud y2{{0, 0, 0}, {0.3, 0.3, 0.3}, {0.9, 0.1, 0}, {0.5, 0.5, 0.5}, {0, 1, 0}};
  for (Reduction r : {Reduction::mean, Reduction::sum}) {
    SCOPED_TRACE(reductionName(r));
    const auto loss = makeLoss({name, {}, r});
    const double a = referenceLoss(name, x, y, r), b = referenceLoss(name, x2, y2, r);
    const double batch = lossValue(*loss, batchOf({x, x2}), batchOf({y, y2}));
    const double expected = r == Reduction::mean ? (a + b) / 2 : a + b;
    EXPECT_NEAR(batch, expected, 1e-12 * std::max(1.0, std::abs(expected)));
  }
}

TEST_P(EveryLoss, RaggedBatchIgnoresPadding) {
  const std::string name = GetParam();
  std::mt19937 rng(testSeed(8));
  const PointCloud x1 = randomCloud(rng, 20), x2 = randomCloud(rng, 9);
  const PointCloud y1 = randomCloud(rng, 15), y2 = randomCloud(rng, 30);
  // Pad element 2 of x and element 1 of y with far-away garbage.
  PointCloud x2p = x2, y1p = y1;
  x2p.resize(20, Eigen::Vector3d(1e3, -1e3, 7));
  y1p.resize(30, Eigen::Vector3d(0, 0, 0));
  ChamferOptions options;
  options.pred_lengths = torch::tensor({20, 9}, torch::kLong);
  options.gt_lengths = torch::tensor({15, 30}, torch::kLong);
  const auto loss = makeLoss({name, {}, Reduction::mean});
  const double ragged = lossValue(*loss, batchOf({x1, x2p}), batchOf({y1p, y2}), options);
  const double expected = (referenceLoss(name, x1, y1, Reduction::mean) +
                           referenceLoss(name, x2, y2, Reduction::mean)) /
                          2;
  EXPECT_NEAR(ragged, expected, 1e-12 * std::max(1.0, std::abs(expected)));
}

/// Central finite differences of the loss against autograd, for pred and for gt.
void checkGradient(const ChamferLoss& loss, const PointCloud& x, const PointCloud& y) {
  torch::Tensor xt = cloudToTensor(x).requires_grad_(true);
  torch::Tensor yt = cloudToTensor(y).requires_grad_(true);
  loss(xt, yt).backward();
  const torch::Tensor gx = xt.grad().clone(), gy = yt.grad().clone();
  const double h = 1e-6;
  auto fd = [&](const torch::Tensor& base, bool is_pred, std::int64_t i, int c) {
    torch::Tensor plus = base.detach().clone(), minus = base.detach().clone();
    plus[0][i][c] += h;
    minus[0][i][c] -= h;
    const double fp =
        is_pred ? lossValue(loss, plus, yt.detach()) : lossValue(loss, xt.detach(), plus);
    const double fm =
        is_pred ? lossValue(loss, minus, yt.detach()) : lossValue(loss, xt.detach(), minus);
    return (fp - fm) / (2 * h);
  };
  for (std::int64_t i = 0; i < xt.size(1); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double expected = fd(xt, true, i, c), got = gx[0][i][c].item<double>();
      EXPECT_NEAR(got, expected, 1e-6 + 1e-5 * std::abs(expected))
          << "d/dpred[" << i << "][" << c << "]";
    }
  }
  for (std::int64_t k = 0; k < yt.size(1); ++k) {
    for (int c = 0; c < 3; ++c) {
      const double expected = fd(yt, false, k, c), got = gy[0][k][c].item<double>();
      EXPECT_NEAR(got, expected, 1e-6 + 1e-5 * std::abs(expected))
          << "d/dgt[" << k << "][" << c << "]";
    }
  }
}

TEST_P(EveryLoss, GradientMatchesFiniteDifferences) {
  const std::string name = GetParam();
  const auto seed = testSeed(31);
  LC_SEED_TRACE(seed);
  std::mt19937 rng(seed);
  for (Reduction r : {Reduction::mean, Reduction::sum}) {
    SCOPED_TRACE(reductionName(r));
    const auto loss = makeLoss({name, {}, r});
    checkGradient(*loss, randomCloud(rng, 7, 0.3), randomCloud(rng, 6, 0.3));
  }
}

TEST_P(EveryLoss, IdenticalCloudsAndDuplicatesGiveFiniteGradients) {
  const std::string name = GetParam();
  std::mt19937 rng(testSeed(41));
  PointCloud x = randomCloud(rng, 30);
  x.push_back(x[0]);  // a duplicate point
  const auto loss = makeLoss({name, {}, Reduction::mean});
  torch::Tensor xt = cloudToTensor(x).requires_grad_(true);
  torch::Tensor value = (*loss)(xt, cloudToTensor(x));
  value.backward();
  EXPECT_TRUE(std::isfinite(value.item<double>()));
  EXPECT_TRUE(torch::isfinite(xt.grad()).all().item<bool>());
  // One point against one point.
  torch::Tensor one = torch::zeros({1, 1, 3}, torch::kDouble).requires_grad_(true);
  torch::Tensor v1 = (*loss)(one, torch::zeros({1, 1, 3}, torch::kDouble));
  v1.backward();
  EXPECT_TRUE(std::isfinite(v1.item<double>()));
  EXPECT_TRUE(torch::isfinite(one.grad()).all().item<bool>());
}

TEST_P(EveryLoss, BadInputIsAClearError) {
  const auto loss = makeLoss({GetParam(), {}, Reduction::mean});
  const torch::Tensor ok = torch::rand({1, 5, 3}, torch::kDouble);
  auto expectMessage = [&](const torch::Tensor& a, const torch::Tensor& b,
                           const std::string& fragment) {
    try {
      (*loss)(a, b);
      ADD_FAILURE() << "no error, expected '" << fragment << "'";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  torch::Tensor nan = ok.clone();
  nan[0][2][1] = std::nan("");
  expectMessage(nan, ok, "non-finite");
  torch::Tensor inf = ok.clone();
  inf[0][0][0] = INFINITY;
  expectMessage(ok, inf, "non-finite");
  expectMessage(torch::zeros({1, 0, 3}, torch::kDouble), ok, "no points");
  expectMessage(torch::rand({5, 3}, torch::kDouble), ok, "expected shape [B, N, 3]");
  expectMessage(torch::rand({1, 5, 2}, torch::kDouble), ok, "expected shape [B, N, 3]");
  expectMessage(torch::ones({1, 5, 3}, torch::kInt), ok, "dtype");
  expectMessage(ok.to(torch::kFloat), ok, "same dtype");
  expectMessage(torch::rand({2, 5, 3}, torch::kDouble), ok, "batch sizes differ");
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryLoss, ::testing::ValuesIn(lossNames()),
                         [](const auto& info) { return info.param; });

TEST(LandauReference, DerivedValuesOfTheNotes) {
  // Two single-point clouds at distance d: mean reduction gives f(d) on each side.
  const auto loss = makeLoss({"landau_reference", {}, Reduction::mean});
  const std::vector<std::tuple<double, double, double>> checks{{0.001, 6.062e-4, NAN},
                                                               {0.1, 5.758e-2, 0.5447},
                                                               {1.0, 0.3190, 0.0848},
                                                               {2.0, 0.2973, -0.0820}};
  for (const auto& [d, f, df] : checks) {
    SCOPED_TRACE("d=" + std::to_string(d));
    torch::Tensor x =
        torch::tensor({0.0, 0.0, d}, torch::kDouble).view({1, 1, 3}).requires_grad_(true);
    torch::Tensor v = (*loss)(x, torch::zeros({1, 1, 3}, torch::kDouble));
    v.backward();
    EXPECT_NEAR(v.item<double>() / 2, f, 5e-4 * f + 1e-7);
    if (!std::isnan(df)) {
      EXPECT_NEAR(x.grad()[0][0][2].item<double>() / 2, df, 5e-4);
    }
  }
  // f' = 0 at d = -log(2 - sqrt(3)) = 1.317.
  const double d0 = -std::log(2 - std::sqrt(3.0));
  torch::Tensor x =
      torch::tensor({d0, 0.0, 0.0}, torch::kDouble).view({1, 1, 3}).requires_grad_(true);
  (*loss)(x, torch::zeros({1, 1, 3}, torch::kDouble)).backward();
  EXPECT_NEAR(x.grad()[0][0][0].item<double>(), 0.0, 1e-12);
}

TEST(WeightedCd, OffsetZeroEvaluatesTheDensityAtD) {
  std::mt19937 rng(testSeed(51));
  const PointCloud x = randomCloud(rng, 25), y = randomCloud(rng, 31);
  for (const char* name : {"chi_squared", "weibull", "log_logistic", "gamma"}) {
    SCOPED_TRACE(name);
    const auto loss = makeLoss({name, {{"offset", "zero"}}, Reduction::sum});
    EXPECT_NEAR(lossValue(*loss, cloudToTensor(x), cloudToTensor(y)),
                referenceLoss(name, x, y, Reduction::sum, /*zero_offset=*/true), 1e-10);
  }
}

TEST(WeightedCd, NonDefaultParametersAndModes) {
  WeightingFunction w = WeightingFunction::defaults(Density::weibull);
  EXPECT_NEAR(w.mode(), 3.5355339, 1e-6);
  EXPECT_NEAR(WeightingFunction::defaults(Density::log_logistic).mode(), 2.8867513, 1e-6);
  EXPECT_DOUBLE_EQ(WeightingFunction::defaults(Density::gamma).mode(), 2.5);
  EXPECT_DOUBLE_EQ(WeightingFunction::defaults(Density::chi_squared).mode(), 1.0);
  w.k = 3;
  w.lambda = 2;
  // Weibull k=3, lambda=2 by hand at x = 1.5.
  const double x = 1.5;
  EXPECT_NEAR(w(x), 1.5 * std::pow(0.75, 2) * std::exp(-std::pow(0.75, 3)), 1e-14);
  const torch::Tensor t = w(torch::tensor({x}, torch::kDouble));
  EXPECT_NEAR(t.item<double>(), w(x), 1e-15);
  const auto loss = makeLoss(parseLossSpec("weibull", {"k=3", "lambda=2"}));
  EXPECT_EQ(loss->parameters().at("k"), "3");
  w.k = -1;
  EXPECT_THROW(w.validate(), std::invalid_argument);
}

TEST(OneSided, IsTheFromSideOnlyAndNotHalved) {
  std::mt19937 rng(testSeed(61));
  const PointCloud p = randomCloud(rng, 12), q = randomCloud(rng, 40);
  const auto loss = makeLoss({"cd_l1", {}, Reduction::mean});
  double expected = 0;
  for (double d2 : side(p, q).d2)
    expected += std::sqrt(d2);
  expected /= 12;
  EXPECT_NEAR(loss->oneSided(cloudToTensor(p), cloudToTensor(q)).item<double>(), expected, 1e-12);
}

TEST(Registry, NamesParametersAndErrorsListChoices) {
  EXPECT_EQ(lossNames().size(), 15u);
  try {
    makeLoss({"cd_l3", {}, Reduction::mean});
    ADD_FAILURE();
  } catch (const InvalidLossSpec& e) {
    EXPECT_NE(std::string(e.what()).find("landau_reference"), std::string::npos) << e.what();
  }
  try {
    parseLossSpec("hyper_cd", {"beta=2"});
    ADD_FAILURE();
  } catch (const InvalidLossSpec& e) {
    EXPECT_NE(std::string(e.what()).find("valid: alpha"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseLossSpec("hyper_cd", {"alpha=abc"}), InvalidLossSpec);
  EXPECT_THROW(parseLossSpec("hyper_cd", {"alpha=-1"}), InvalidLossSpec);
  EXPECT_THROW(parseLossSpec("hyper_cd", {"alpha"}), InvalidLossSpec);
  EXPECT_THROW(parseLossSpec("landau", {"offset=middle"}), InvalidLossSpec);
  EXPECT_THROW(parseLossSpec("landau", {}, "median"), InvalidLossSpec);
  EXPECT_THROW(parseLossSpec("cd_l1", {"alpha=1"}), InvalidLossSpec);
  EXPECT_EQ(defaultParameters("info_cd").at("tau"), "2");
  EXPECT_EQ(defaultParameters("gamma").at("theta"), "2.5");

  const YAML::Node node = YAML::Load("{name: gamma, params: {k: 3, theta: 1.5}, reduction: sum}");
  const LossSpec spec = lossSpecFromYaml(node);
  EXPECT_EQ(spec.name, "gamma");
  EXPECT_EQ(spec.reduction, Reduction::sum);
  EXPECT_EQ(makeLoss(spec)->parameters().at("theta"), "1.5");
  EXPECT_THROW(lossSpecFromYaml(YAML::Load("{params: {k: 3}}")), InvalidLossSpec);
  EXPECT_THROW(lossSpecFromYaml(YAML::Load("{name: gamma, params: {q: 3}}")), InvalidLossSpec);
}

TEST(Registry, ShippedConfigListsEveryLossWithItsDefaults) {
  const YAML::Node config = YAML::LoadFile(std::string(LC_SOURCE_DIR) + "/config/losses.yaml");
  std::vector<std::string> names;
  for (const auto& entry : config["losses"]) {
    const LossSpec spec = lossSpecFromYaml(entry);
    names.push_back(spec.name);
    const auto loss = makeLoss(spec);
    // The listed parameters are the defaults: the same values as a spec without params.
    EXPECT_EQ(loss->parameters(), makeLoss({spec.name, {}, Reduction::mean})->parameters())
        << spec.name;
  }
  EXPECT_EQ(names, lossNames());
}

TEST(MultiStage, WeightedSumOverFarthestPointSubsetsPlusPartialTerm) {
  std::mt19937 rng(testSeed(71));
  const torch::Tensor coarse = cloudToTensor(randomCloud(rng, 16)).requires_grad_(true);
  const torch::Tensor fine = cloudToTensor(randomCloud(rng, 64)).requires_grad_(true);
  const torch::Tensor gt = cloudToTensor(randomCloud(rng, 48));
  const torch::Tensor partial = cloudToTensor(randomCloud(rng, 10));
  std::shared_ptr<const ChamferLoss> loss = makeLoss({"landau", {}, Reduction::mean});
  StageComposition composition;
  composition.stage_weights = {0.5, 1.0};
  composition.partial_weight = 2.0;
  composition.scale = 1e3;
  const MultiStageLoss multi(loss, composition);
  const auto terms = multi({coarse, fine}, gt, partial);
  const double coarse_term = lossValue(*loss, coarse, farthestPointSubset(gt, 16));
  const double fine_term = lossValue(*loss, fine, gt);  // 64 >= 48: the full gt
  const double partial_term = loss->oneSided(partial, fine).item<double>();
  EXPECT_NEAR(terms.stages[0].item<double>(), coarse_term, 1e-14);
  EXPECT_NEAR(terms.stages[1].item<double>(), fine_term, 1e-14);
  EXPECT_NEAR(terms.total.item<double>(), 1e3 * (0.5 * coarse_term + fine_term + 2 * partial_term),
              1e-10);
  terms.total.backward();
  EXPECT_TRUE(coarse.grad().defined());
  EXPECT_GT(coarse.grad().abs().sum().item<double>(), 0);
  EXPECT_THROW(multi({coarse}, gt, partial), std::invalid_argument);
  composition.stage_weights = {};
  EXPECT_THROW(MultiStageLoss(loss, composition), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_completion

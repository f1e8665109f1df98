// Loss distillation: gradient weights, the objective, a synthetic case with a known answer,
// and histogram files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "lidar_completion/losses/distillation.h"

namespace lidar_completion {
namespace {

TEST(GradientWeights, HyperCdClosedFormAndLimit) {
  EXPECT_DOUBLE_EQ(hyperCdGradientWeight(0.0, 1.0), std::sqrt(2.0));
  EXPECT_NEAR(hyperCdGradientWeight(1e-9, 2.0), 2.0, 1e-9);
  const double d = 0.3, a = 1.5;
  EXPECT_NEAR(hyperCdGradientWeight(d, a), 2 * a * d / std::sqrt(std::pow(1 + a * d * d, 2) - 1),
              1e-12);
  // It is d/dd arccosh(1 + a d^2).
  const double h = 1e-6;
  EXPECT_NEAR(
      hyperCdGradientWeight(d, a),
      (std::acosh(1 + a * (d + h) * (d + h)) - std::acosh(1 + a * (d - h) * (d - h))) / (2 * h),
      1e-7);
}

TEST(GradientWeights, ExactApproximationsAgreeWhereTheyShould) {
  const std::vector<double> d = DistanceDistribution::uniformGrid().d;
  for (Density density : allDensities()) {
    SCOPED_TRACE(densityName(density));
    const WeightingFunction w = WeightingFunction::defaults(density);
    const auto exact = weightedGradientWeights(w, d, GradientWeightMethod::exact);
    const auto fd = weightedGradientWeights(w, d, GradientWeightMethod::forward_difference, 1e-7);
    const auto only = weightedGradientWeights(w, d, GradientWeightMethod::density_only);
    for (std::size_t i = 0; i < d.size(); ++i) {
      // Exact: f'(m + d) d + f(m + d), here checked by a central difference of f(m + d) d.
      const double m = w.mode(), h = 1e-6;
      const double central =
          ((w(m + d[i] + h) * (d[i] + h)) - (w(m + d[i] - h) * (d[i] - h))) / (2 * h);
      EXPECT_NEAR(exact[i], central, 1e-7 * std::max(1.0, std::abs(central)));
      EXPECT_NEAR(fd[i], exact[i], 1e-6 * std::max(1.0, std::abs(exact[i])));
      EXPECT_DOUBLE_EQ(only[i], w(m + d[i]));
    }
  }
}

TEST(Distillation, RecoversAKnownBestParameter) {
  // The reference curve is itself the rescaled z_W of gamma(k=2, theta=2.5) on a wide grid, so
  // the grid search must find exactly those parameters for gamma, with objective ~0.
  const DistanceDistribution dist = DistanceDistribution::uniformGrid(0.0, 2.0, 0.02);
  WeightingFunction truth = WeightingFunction::defaults(Density::gamma);
  std::vector<double> reference =
      weightedGradientWeights(truth, dist.d, GradientWeightMethod::exact);
  const double max_ref = *std::max_element(reference.begin(), reference.end());
  for (double& v : reference)
    v /= max_ref;
  DistillationConfig config;
  config.densities = {Density::gamma, Density::normal};
  const auto results = distill(dist, config, reference);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].best.density, Density::gamma);
  EXPECT_NEAR(results[0].best.k, 2.0, 1e-9);
  EXPECT_NEAR(results[0].best.theta, 2.5, 1e-9);
  EXPECT_LT(results[0].objective, 1e-12);
  EXPECT_GT(results[1].objective, 1e-4);
  EXPECT_EQ(results[0].candidates, 41u * 40u);
}

TEST(Distillation, PaperGridRanksAllEightDensities) {
  const auto results = distill(DistanceDistribution::uniformGrid());
  ASSERT_EQ(results.size(), 8u);
  for (std::size_t i = 1; i < results.size(); ++i) {
    EXPECT_LE(results[i - 1].objective, results[i].objective);
  }
  for (const auto& r : results) {
    EXPECT_TRUE(std::isfinite(r.objective)) << densityName(r.best.density);
    EXPECT_EQ(r.z_w.size(), 51u);
  }
}

TEST(Distillation, ObjectiveIsInfiniteWithoutAPositiveMaximum) {
  EXPECT_TRUE(std::isinf(matchingObjective({1, 1}, {-1, -2}, {0.5, 0.5})));
  EXPECT_TRUE(std::isinf(matchingObjective({1, 1}, {NAN, 1}, {0.5, 0.5})));
  EXPECT_DOUBLE_EQ(matchingObjective({1, 0.5}, {2, 1}, {0.5, 0.5}), 0.0);
}

TEST(Histogram, InterpolatedOntoThePaperGridAndNormalised) {
  const auto path = std::filesystem::temp_directory_path() / "lc_hist_ok.csv";
  std::ofstream(path) << "d,p\n0,0\n0.005,1\n0.01,0\n";
  const DistanceDistribution dist = DistanceDistribution::fromHistogram(path.string());
  ASSERT_EQ(dist.d.size(), 51u);
  double total = 0;
  for (double p : dist.p)
    total += p;
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_NEAR(dist.p[25] / dist.p[12], 1.0 / (12.0 / 25.0), 1e-9);  // triangle peak at 0.005
  EXPECT_EQ(dist.p[0], 0.0);
}

TEST(Histogram, WrittenByTrainingAndReadByDistillation) {
  DistanceHistogram histogram;
  // Three distances in the bin [0.001, 0.0012), one in [0.003, 0.0032), one beyond 0.05.
  histogram.addSquared({0.0011 * 0.0011, 0.00105 * 0.00105, 0.00119 * 0.00119});
  histogram.addSquared({0.0031 * 0.0031, 0.07 * 0.07});
  const auto path = std::filesystem::temp_directory_path() / "lc_hist_written.csv";
  histogram.write(path.string());
  std::ifstream in(path);
  std::string comment, header, row;
  std::getline(in, comment);
  std::getline(in, header);
  EXPECT_NE(comment.find("share beyond 0.05: 0.2"), std::string::npos) << comment;
  EXPECT_EQ(header, "d,p");
  int rows = 0;
  double total = 0;
  while (std::getline(in, row)) {
    const double d = std::stod(row.substr(0, row.find(','))),
                 p = std::stod(row.substr(row.find(',') + 1));
    if (rows == 5) {
      EXPECT_NEAR(d, 0.0011, 1e-12);
      EXPECT_NEAR(p, 0.6, 1e-12);
    }
    if (rows == 15) {
      EXPECT_NEAR(p, 0.2, 1e-12);
    }
    total += p;
    ++rows;
  }
  EXPECT_EQ(rows, 250);  // bins of 2e-4 up to 0.05
  EXPECT_NEAR(total, 0.8, 1e-9);
  const DistanceDistribution dist = DistanceDistribution::fromHistogram(path.string());
  EXPECT_EQ(dist.source, path.string());
  EXPECT_GT(dist.p[5] + dist.p[6], 0.0);
  EXPECT_THROW(histogram.write("/nonexistent_dir/h.csv"), std::runtime_error);
}

TEST(Histogram, BadFilesNameFileAndLine) {
  const auto dir = std::filesystem::temp_directory_path();
  auto expectError = [&](const std::string& name, const std::string& text,
                         const std::string& where) {
    const auto path = dir / name;
    std::ofstream(path) << text;
    try {
      DistanceDistribution::fromHistogram(path.string());
      ADD_FAILURE() << "no error for " << name;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path.string() + where), std::string::npos) << e.what();
    }
  };
  expectError("lc_hist_text.csv", "d,p\n0,1\nzero,one\n", ":3");
  expectError("lc_hist_neg.csv", "0,1\n0.001,-1\n", ":2");
  expectError("lc_hist_order.csv", "0,1\n0.002,1\n0.001,1\n", ":3");
  expectError("lc_hist_short.csv", "0,1\n", ": need at least two");
  EXPECT_THROW(DistanceDistribution::fromHistogram((dir / "lc_missing.csv").string()),
               std::runtime_error);
}

}  // namespace
}  // namespace lidar_completion

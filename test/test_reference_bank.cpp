// The MMD bank (core/reference_bank.h): every search mode and the gate's threshold query against
// brute force, on car-like clouds that differ only a little; bad banks and settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "lidar_completion/core/metrics.h"
#include "lidar_completion/core/reference_bank.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

using test::testSeed;

/// n points on the surface of a box of the given size centred at the origin: car-like bank
/// clouds that differ only a little, the hard case for pruning.
PointCloud boxSurface(std::mt19937& rng, std::size_t n, const Eigen::Vector3d& size) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::uniform_int_distribution<int> face(0, 5);
  PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const int f = face(rng);
    p[f / 2] = f % 2 ? 0.5 : -0.5;
    cloud.push_back(p.cwiseProduct(size));
  }
  return cloud;
}

/// n points on the surface of a car-like box: length 1, width 0.42 and height 0.33, each +-0.08.
PointCloud carLikeSurface(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> jitter(-0.08, 0.08);
  const Eigen::Vector3d size(1.0, 0.42 + jitter(rng), 0.33 + jitter(rng));
  return boxSurface(rng, n, size);
}

/// within(threshold) against the brute-force minimum `best`: below it (no), at it and above (yes,
/// with a cloud that really is within), on one and on several search threads.
void expectGateAnswersLikeBruteForce(const ReferenceBank& bank, const ReferenceBank& threaded,
                                     const PointCloud& completion,
                                     const std::vector<PointCloud>& clouds, double best) {
  for (const double t : {best * 0.5, best * (1 - 1e-6), best, best * (1 + 1e-6), best * 2}) {
    SCOPED_TRACE("threshold " + std::to_string(t / best) + " x the minimum");
    for (const ReferenceBank* b : {&bank, &threaded}) {
      ReferenceBank::Match match{-1, clouds.size()};
      const bool yes = b->within(completion, t, &match);
      EXPECT_EQ(yes, best <= t);
      // The node's overload (the completion indexed once) answers alike, with the same match.
      ReferenceBank::Match indexed_match{-1, clouds.size()};
      EXPECT_EQ(b->within(IndexedCloud(completion), t, &indexed_match), yes);
      EXPECT_EQ(indexed_match.index, match.index);
      EXPECT_EQ(indexed_match.cd_l2, match.cd_l2);
      if (!yes) {
        EXPECT_EQ(match.index, clouds.size()) << "match untouched on a no";
        continue;
      }
      ASSERT_LT(match.index, clouds.size());
      EXPECT_LE(match.cd_l2, t * (1 + 1e-12));
      const double exact = chamferMetrics(completion, clouds[match.index]).cd_l2;
      EXPECT_LE(exact, t * (1 + 1e-12)) << "the cloud given is within the threshold";
      EXPECT_LE(exact, match.cd_l2 * (1 + 1e-12)) << "match.cd_l2 bounds its CD-L2 from above";
    }
  }
}

// The gate's quick upper bound: at a threshold well above the minimum (the node's case: max_mmd
// 0.01 against a typical MMD of 0.001) within() answers from it, with no pruned search, and the
// bound it returns is a true upper bound of that cloud's CD-L2.
TEST(ReferenceBankTest, QuickUpperBoundAnswersLooseThresholdsAndBoundsFromAbove) {
  const auto seed = testSeed(23);
  LC_SEED_TRACE(seed);
  std::mt19937 rng(seed);
  std::vector<PointCloud> bank_clouds;
  for (int i = 0; i < 12; ++i)
    bank_clouds.push_back(carLikeSurface(rng, 4000));
  ReferenceBankConfig config;
  config.distance_field_nodes = 1 << 16;
  const ReferenceBank bank(bank_clouds, {}, config);
  for (int trial = 0; trial < 4; ++trial) {
    const PointCloud completion = carLikeSurface(rng, 2048);
    const double best = bank.closest(completion, BankSearch::brute_force).cd_l2;
    ReferenceBank::SearchStats stats;
    ReferenceBank::Match match{-1, bank.size()};
    ASSERT_TRUE(bank.within(completion, 10 * best, &match, &stats));
    EXPECT_GE(stats.quick_bounds, 1u);
    EXPECT_EQ(stats.second_bounds, 0u) << "answered by the quick bound, no pruned search";
    EXPECT_EQ(stats.exact_started, 0u);
    ASSERT_LT(match.index, bank.size());
    const double exact = chamferMetrics(completion, bank_clouds[match.index]).cd_l2;
    EXPECT_LE(exact, match.cd_l2) << "the quick bound is an upper bound";
    EXPECT_LE(match.cd_l2, 10 * best);
    // Below the minimum the quick bound cannot say yes; the pruned search says no.
    EXPECT_FALSE(bank.within(completion, best * 0.999, nullptr, &stats));
    EXPECT_GT(stats.second_bounds + stats.field_queries, 0u);
  }
}

TEST(ReferenceBankTest, EverySearchFindsTheBruteForceMinimum) {
  const auto seed = testSeed(21);
  LC_SEED_TRACE(seed);
  std::mt19937 rng(seed);
  std::vector<PointCloud> bank_clouds;
  for (int i = 0; i < 30; ++i)
    bank_clouds.push_back(carLikeSurface(rng, 1500 + 37 * i));
  bank_clouds.push_back(bank_clouds[4]);  // an exact duplicate: ties go to the lower index
  ReferenceBankConfig config;
  config.distance_field_nodes = 20000;
  config.num_threads = 2;
  const ReferenceBank bank(bank_clouds, {}, config);
  config.search_threads = 3;  // the worker pool's path: more threads than this machine's cores
  const ReferenceBank threaded_bank(bank_clouds, {}, config);
  std::vector<PointCloud> completions;
  for (int trial = 0; trial < 6; ++trial) {
    completions.push_back(carLikeSurface(rng, 512));
  }
  completions.push_back(bank_clouds[4]);  // distance 0 to two bank clouds
  PointCloud large = bank_clouds[2];      // mostly outside the grid: bounds loosen, stay exact
  for (auto& p : large)
    p *= 2.5;
  completions.push_back(large);
  completions.push_back({{0.1, 0.0, 0.0}});  // a single point
  std::size_t pruned_queries = 0, brute_queries = 0;
  for (std::size_t c = 0; c < completions.size(); ++c) {
    SCOPED_TRACE("completion " + std::to_string(c));
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_index = 0;
    for (std::size_t i = 0; i < bank_clouds.size(); ++i) {
      const double v = chamferMetrics(completions[c], bank_clouds[i]).cd_l2;
      if (v < best) {
        best = v;
        best_index = i;
      }
    }
    ReferenceBank::SearchStats pruned_stats, brute_stats;
    const auto pruned = bank.closest(completions[c], BankSearch::pruned, &pruned_stats);
    const auto early = bank.closest(completions[c], BankSearch::early_exit);
    const auto brute = bank.closest(completions[c], BankSearch::brute_force, &brute_stats);
    const auto threaded = threaded_bank.closest(completions[c]);
    for (const auto& match : {pruned, early, brute, threaded}) {
      EXPECT_EQ(match.index, best_index);
      EXPECT_NEAR(match.cd_l2, best, 1e-12 * best + 1e-300);
    }
    EXPECT_GE(pruned_stats.exact_completed, 1u);
    pruned_queries += pruned_stats.exact_queries + pruned_stats.field_queries;
    expectGateAnswersLikeBruteForce(bank, threaded_bank, completions[c], bank_clouds, best);
    brute_queries += brute_stats.exact_queries;
  }
  EXPECT_EQ(bank.closest(completions[6]).index, 4u);
  // Two callers at once on one bank (the second gets its own scratch buffers): same answers.
  std::vector<ReferenceBank::Match> alone, together(completions.size());
  for (const auto& completion : completions)
    alone.push_back(threaded_bank.closest(completion));
  std::thread other([&] {
    for (std::size_t c = 0; c < completions.size(); c += 2)
      together[c] = threaded_bank.closest(completions[c]);
  });
  for (std::size_t c = 1; c < completions.size(); c += 2)
    together[c] = threaded_bank.closest(completions[c]);
  other.join();
  for (std::size_t c = 0; c < completions.size(); ++c) {
    EXPECT_EQ(together[c].index, alone[c].index);
    EXPECT_EQ(together[c].cd_l2, alone[c].cd_l2);
  }
  // The bounds must do real work: far fewer queries than summing every bank cloud.
  EXPECT_LT(pruned_queries * 4, brute_queries);
  const std::vector<PointCloud> two{bank_clouds[3], bank_clouds[7]};
  EXPECT_NEAR(minimumMatchingDistance(two, bank), 0.0, 1e-15);
}

TEST(ReferenceBankTest, BadBanksAndSettingsAreClearErrors) {
  EXPECT_THROW(ReferenceBank({}), InvalidInput);
  const PointCloud ok{{0, 0, 0}, {1, 0, 0}}, nan{{0, std::nan(""), 0}};
  EXPECT_THROW(ReferenceBank({ok, PointCloud{}}), InvalidInput);
  EXPECT_THROW(ReferenceBank({ok, nan}), InvalidInput);
  EXPECT_THROW(ReferenceBank({ok}, {"a", "b"}), InvalidInput);
  ReferenceBankConfig config;
  config.completion_cell_factor = 0;
  EXPECT_THROW(ReferenceBank({ok}, {}, config), InvalidInput);
  const ReferenceBank bank({ok});
  EXPECT_THROW(bank.closest(PointCloud{}), InvalidInput);
  EXPECT_THROW(bank.closest(nan), InvalidInput);
  EXPECT_THROW(bank.within(ok, -1.0), InvalidInput);
  EXPECT_THROW(bank.within(ok, std::nan("")), InvalidInput);
  EXPECT_THROW(bank.within(ok, std::numeric_limits<double>::infinity()), InvalidInput);
  EXPECT_THROW(bank.within(nan, 1.0), InvalidInput);
  // A flat or single-point bank still gets a valid grid.
  const ReferenceBank flat({PointCloud{{0, 0, 0}}});
  EXPECT_EQ(flat.closest(ok).index, 0u);
  EXPECT_NEAR(flat.closest(ok).cd_l2, (0.0 + 1.0) / 2 + 0.0, 1e-12);
}

}  // namespace
}  // namespace lidar_completion

// The worker pool (core/parallel.h) every multi-threaded stage runs on: each item once, errors
// rethrown, concurrent runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "lidar_completion/core/parallel.h"

namespace lidar_completion {
namespace {

TEST(WorkerPool, RunsEveryItemOnceAcrossManyRuns) {
  WorkerPool pool(3);
  EXPECT_EQ(pool.threads(), 3);
  for (std::size_t count : {0u, 1u, 2u, 7u, 1000u}) {
    for (int round = 0; round < 50; ++round) {
      std::vector<std::atomic<int>> hits(count);
      pool.run(count, [&](std::size_t i) { ++hits[i]; });
      for (std::size_t i = 0; i < count; ++i)
        ASSERT_EQ(hits[i].load(), 1) << "count " << count << " item " << i;
    }
  }
}

TEST(WorkerPool, RethrowsTheFirstErrorAndStaysUsable) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.run(100,
                        [](std::size_t i) {
                          if (i == 37)
                            throw std::runtime_error("item 37");
                        }),
               std::runtime_error);
  std::atomic<std::size_t> sum{0};
  pool.run(10, [&](std::size_t i) { sum += i; });
  EXPECT_EQ(sum.load(), 45u);
}

TEST(WorkerPool, ConcurrentRunsFromTwoThreadsBothComplete) {
  WorkerPool pool(2);
  std::atomic<std::size_t> a{0}, b{0};
  std::thread other([&] {
    for (int r = 0; r < 200; ++r)
      pool.run(16, [&](std::size_t) { ++a; });
  });
  for (int r = 0; r < 200; ++r)
    pool.run(16, [&](std::size_t) { ++b; });
  other.join();
  EXPECT_EQ(a.load(), 200u * 16u);
  EXPECT_EQ(b.load(), 200u * 16u);
}

// The node's batches: groups of about equal points, each in input order, every item once.
TEST(BalancedGroups, SplitsByWeightAndKeepsEachGroupInOrder) {
  const std::vector<std::size_t> weights{100, 900, 300, 300, 250, 50};
  const auto groups = balancedGroups(weights, 2);
  ASSERT_EQ(groups.size(), 2u);
  std::vector<std::size_t> all;
  for (const auto& group : groups) {
    EXPECT_TRUE(std::is_sorted(group.begin(), group.end()));
    all.insert(all.end(), group.begin(), group.end());
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
  // Largest first to the lightest: 900 + 50 against 300 + 300 + 250 + 100, 950 each.
  EXPECT_EQ(groups[0], (std::vector<std::size_t>{1, 5}));
  EXPECT_EQ(groups[1], (std::vector<std::size_t>{0, 2, 3, 4}));
  EXPECT_EQ(balancedGroups({5, 5}, 8).size(), 2u);  // no empty groups
  EXPECT_EQ(balancedGroups({5, 5, 5}, 1), (std::vector<std::vector<std::size_t>>{{0, 1, 2}}));
  EXPECT_TRUE(balancedGroups({}, 2).empty());
  EXPECT_THROW(balancedGroups({1}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_completion

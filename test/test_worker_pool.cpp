// The worker pool (core/parallel.h) every multi-threaded stage runs on: each item once, errors
// rethrown, concurrent runs.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace lidar_completion

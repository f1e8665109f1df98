#pragma once
// Helpers shared by the test suites: seeded random clouds, with the seed printed on failure.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion::test {

/// A seed from LC_TEST_SEED (to reproduce a failure) or a fixed default.
inline std::uint32_t testSeed(std::uint32_t fallback) {
  if (const char* s = std::getenv("LC_TEST_SEED"))
    return static_cast<std::uint32_t>(std::stoul(s));
  return fallback;
}

inline PointCloud randomCloud(std::mt19937& rng, std::size_t n, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  PointCloud cloud(n);
  for (auto& p : cloud)
    p = {u(rng), u(rng), u(rng)};
  return cloud;
}

/// Adds "seed=N" to every failure message in the scope.
#define LC_SEED_TRACE(seed)         \
  SCOPED_TRACE(::testing::Message() \
               << "seed=" << (seed) << " (rerun with LC_TEST_SEED=" << (seed) << ")")

}  // namespace lidar_completion::test

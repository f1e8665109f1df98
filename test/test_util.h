#pragma once
// Helpers shared by the test suites: seeded random clouds, with the seed printed on failure.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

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

/// Two clouds of the same size, point by point within `tolerance` (each coordinate).
inline void expectCloudsNear(const PointCloud& a, const PointCloud& b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, (a[i] - b[i]).cwiseAbs().maxCoeff());
  EXPECT_LE(worst, tolerance) << "the largest coordinate difference of " << a.size() << " points";
}

/// A real scan by file name: the repository's test/data/real/ first, then the shared data folder
/// beside the repository (LC_SHARED_DATA_DIR/real: files that may not be redistributed, such as
/// the ShapeNet-derived PCN demo car). "" when neither has it: the caller says what it skips.
inline std::string realScan(const std::string& file) {
  for (const std::string& dir :
       {std::string(LC_REAL_DATA_DIR), std::string(LC_SHARED_DATA_DIR) + "/real"}) {
    if (std::filesystem::is_regular_file(dir + "/" + file))
      return dir + "/" + file;
  }
  return "";
}

/// A folder of this test process under the system's temp folder (`prefix` + pid), created.
/// What `config.validate()` throws (std::invalid_argument's message), or "" when it accepts.
template <typename Config>
std::string validationError(const Config& config) {
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

inline std::filesystem::path tempDir(const std::string& prefix) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// Adds "seed=N" to every failure message in the scope.
#define LC_SEED_TRACE(seed)         \
  SCOPED_TRACE(::testing::Message() \
               << "seed=" << (seed) << " (rerun with LC_TEST_SEED=" << (seed) << ")")

}  // namespace lidar_completion::test

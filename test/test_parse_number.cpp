// The one parser of numbers in text from outside (core/parse_number.h).
#include <gtest/gtest.h>

#include <cmath>

#include "lidar_completion/core/parse_number.h"

namespace lidar_completion {
namespace {

TEST(ParseWholeNumber, AWordIsANumberOnlyWhenAllOfItIsOne) {
  EXPECT_EQ(parseWholeNumber("1.5"), 1.5);
  EXPECT_EQ(parseWholeNumber("-2e3"), -2000.0);
  EXPECT_EQ(parseWholeNumber("0"), 0.0);
  EXPECT_TRUE(std::isnan(*parseWholeNumber("nan")));  // finiteness is the caller's check
  EXPECT_TRUE(std::isinf(*parseWholeNumber("inf")));
  for (const char* bad : {"", "1.5m", "1,5", "x", "1.5 ", "--1", "e5"})
    EXPECT_FALSE(parseWholeNumber(bad).has_value()) << "'" << bad << "'";
}

}  // namespace
}  // namespace lidar_completion

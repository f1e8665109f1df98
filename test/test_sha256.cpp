// SHA-256 (core/sha256.h: the model files' checksums) against the FIPS 180-2 test vectors.
#include <gtest/gtest.h>

#include <string>

#include "lidar_completion/core/sha256.h"

namespace lidar_completion {
namespace {

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex(std::string(1000, 'a')).substr(0, 16), "41edece42d63e8d9");
}

}  // namespace
}  // namespace lidar_completion

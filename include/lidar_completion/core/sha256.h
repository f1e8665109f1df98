#pragma once
#include <string>

namespace lidar_completion {

/// SHA-256 of a byte string, as 64 lowercase hex digits.
std::string sha256Hex(const std::string& bytes);
/// SHA-256 of a file's contents; throws std::runtime_error when it cannot be read.
std::string sha256OfFile(const std::string& path);

}  // namespace lidar_completion

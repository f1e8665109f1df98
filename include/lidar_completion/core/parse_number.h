#pragma once
/// The one number parser for text from outside (ASCII PCD/PLY coordinates, KITTI files, loss
/// parameters, CLI output): a word is a number only when all of it is one.

#include <optional>
#include <string>

namespace lidar_completion {

/// The value of `word` when strtod reads all of it (so "1.5", "-2e3", "nan" and "inf" are numbers;
/// "", "1.5m" and "1,5" are not); std::nullopt otherwise. Finiteness is the caller's check.
std::optional<double> parseWholeNumber(const std::string& word);

}  // namespace lidar_completion

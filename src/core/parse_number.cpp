#include "lidar_completion/core/parse_number.h"

#include <cstdlib>

namespace lidar_completion {

std::optional<double> parseWholeNumber(const std::string& word) {
  if (word.empty())
    return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(word.c_str(), &end);
  if (end != word.c_str() + word.size())
    return std::nullopt;
  return value;
}

}  // namespace lidar_completion

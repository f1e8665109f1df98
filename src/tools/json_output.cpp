#include "json_output.h"

#include <iostream>
#include <optional>

#include "lidar_completion/core/parse_number.h"

namespace lidar_completion::tools {

nlohmann::json parametersToJson(const ParameterMap& params) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, value] : params) {
    if (const std::optional<double> number = parseWholeNumber(value)) {
      out[key] = *number;
    } else {
      out[key] = value;
    }
  }
  return out;
}

void printJson(const nlohmann::json& value) {
  std::cout << value.dump() << std::endl;
}

}  // namespace lidar_completion::tools

#include "json_output.h"

#include <cstdlib>
#include <iostream>

namespace lidar_completion::tools {

nlohmann::json parametersToJson(const ParameterMap& params) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, value] : params) {
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    if (!value.empty() && end == value.c_str() + value.size()) {
      out[key] = number;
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

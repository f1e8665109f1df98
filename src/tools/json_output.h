#pragma once
#include <nlohmann/json.hpp>

#include "lidar_completion/losses/losses.h"

namespace lidar_completion::tools {

/// Parameters as JSON: numbers as numbers, other values (offset) as strings.
nlohmann::json parametersToJson(const ParameterMap& params);
/// Prints one JSON object on a line of its own, with doubles at full precision.
void printJson(const nlohmann::json& value);

}  // namespace lidar_completion::tools

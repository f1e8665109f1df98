#pragma once
#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace lidar_completion {

/// What a parameter of type T must look like, for error messages.
template <typename T>
const char* parameterTypeName() {
  if constexpr (std::is_same_v<T, bool>)
    return "true or false";
  else if constexpr (std::is_integral_v<T>)
    return "an integer";
  else if constexpr (std::is_floating_point_v<T>)
    return "a number";
  else if constexpr (std::is_same_v<T, std::string>)
    return "a string";
  else
    return "a list of strings";
}

/// A private parameter, or `fallback` when it is not set (the default's type selects the
/// parameter's type). A parameter set to a value of another type (`num_threads: two`, a number
/// for a string) throws std::invalid_argument naming it: roscpp's param() would silently fall
/// back to the default.
template <typename T>
T readParam(const ros::NodeHandle& pnh, const std::string& name, const T& fallback) {
  if (!pnh.hasParam(name))
    return fallback;
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    // roscpp would truncate 2.5 to 2 without a word: an integer parameter must be one.
    XmlRpc::XmlRpcValue raw;
    if (pnh.getParam(name, raw) && raw.getType() != XmlRpc::XmlRpcValue::TypeInt) {
      throw std::invalid_argument("~" + name + " must be " + parameterTypeName<T>() +
                                  " (check its type in the YAML or launch file)");
    }
  }
  T value;
  if (!pnh.getParam(name, value)) {
    throw std::invalid_argument("~" + name + " must be " + parameterTypeName<T>() +
                                " (check its type in the YAML or launch file)");
  }
  return value;
}

/// A count (points, objects) read as an int, ROS having no unsigned type: `fallback` when unset;
/// below `min` throws std::invalid_argument "~<name> must be >= <min>, got <value>".
inline std::size_t readCount(const ros::NodeHandle& pnh, const std::string& name,
                             std::size_t fallback, int min) {
  const int value = readParam(pnh, name, static_cast<int>(fallback));
  if (value < min) {
    throw std::invalid_argument("~" + name + " must be >= " + std::to_string(min) + ", got " +
                                std::to_string(value));
  }
  return static_cast<std::size_t>(value);
}

}  // namespace lidar_completion

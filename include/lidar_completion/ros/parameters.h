#pragma once
#include <ros/node_handle.h>

#include <string>

namespace lidar_completion {

/// A private parameter with its default (the default's type selects the parameter's type).
template <typename T>
T readParam(const ros::NodeHandle& pnh, const std::string& name, const T& fallback) {
  T value;
  pnh.param<T>(name, value, fallback);
  return value;
}

}  // namespace lidar_completion

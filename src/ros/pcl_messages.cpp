#include "lidar_completion/ros/pcl_messages.h"

#include <pcl_conversions/pcl_conversions.h>

#include <algorithm>
#include <string>

#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

sensor_msgs::PointCloud2 toMessage(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  sensor_msgs::PointCloud2 msg;
  pcl::toROSMsg(cloud, msg);
  return msg;
}

pcl::PointCloud<pcl::PointXYZ> pclFromMessage(const sensor_msgs::PointCloud2& msg) {
  for (const char* name : {"x", "y", "z"}) {
    const bool present = std::any_of(msg.fields.begin(), msg.fields.end(),
                                     [&](const auto& f) { return f.name == name; });
    if (!present)
      throw InvalidInput(std::string("PointCloud2 has no field '") + name + "'");
  }
  pcl::PointCloud<pcl::PointXYZ> out;
  pcl::fromROSMsg(msg, out);
  return out;
}

}  // namespace lidar_completion

#pragma once
/// PointCloud2 <-> pcl::PointCloud through pcl_conversions (pcl::toROSMsg / pcl::fromROSMsg;
/// library lidar_completion_pcl). The message header's stamp and frame become the PCL cloud's
/// and back.
///
/// pcl_ros is not a dependency: Debian 12 does not package it. What interoperates with pcl_ros
/// stacks is the wire format: every cloud this package publishes is a sensor_msgs/PointCloud2
/// with FLOAT32 x, y, z (and intensity or measured), the layout pcl::fromROSMsg reads into
/// pcl::PointXYZ or pcl::PointXYZI; the nodes read any PointCloud2 with FLOAT32 or FLOAT64 x, y,
/// z, which includes what pcl::toROSMsg writes.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <sensor_msgs/PointCloud2.h>

namespace lidar_completion {

sensor_msgs::PointCloud2 toMessage(const pcl::PointCloud<pcl::PointXYZ>& cloud);
/// Throws InvalidInput naming the missing field when the message has no x, y or z.
pcl::PointCloud<pcl::PointXYZ> pclFromMessage(const sensor_msgs::PointCloud2& msg);

}  // namespace lidar_completion

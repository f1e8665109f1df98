// The PCL bridge (library lidar_completion_pcl): our clouds <-> pcl::PointCloud, and PointCloud2
// through pcl_conversions against our own reader and writer.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <pcl_conversions/pcl_conversions.h>

#include "lidar_completion/pcl/pcl_bridge.h"
#include "lidar_completion/ros/cloud_conversion.h"
#include "lidar_completion/ros/pcl_messages.h"

namespace lidar_completion {
namespace {

PointCloud someCloud() {
  PointCloud c;
  for (int i = 0; i < 50; ++i)
    c.emplace_back(0.5 * i, std::sin(i) * 3, -1.25 + 0.01 * i);
  return c;
}

TEST(PclBridge, CloudsRoundTripWithIntensityAndNonFinitePoints) {
  PointCloud cloud = someCloud();
  const pcl::PointCloud<pcl::PointXYZ> p = toPcl(cloud);
  ASSERT_EQ(p.size(), cloud.size());
  EXPECT_TRUE(p.is_dense);
  const PointCloud back = fromPcl(p);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    EXPECT_LT((back[i] - cloud[i]).norm(), 1e-5);  // float precision
  cloud[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(toPcl(cloud).is_dense);
  EXPECT_TRUE(std::isnan(fromPcl(toPcl(cloud))[3].x()));
  std::vector<float> intensity(cloud.size(), 0.25f);
  intensity[7] = 0.75f;
  std::vector<float> read;
  const PointCloud with = fromPcl(toPcl(cloud, intensity), &read);
  EXPECT_EQ(with.size(), cloud.size());
  EXPECT_EQ(read, intensity);
  intensity.pop_back();
  EXPECT_THROW(toPcl(cloud, intensity), InvalidInput);
}

TEST(PclBridge, PointCloud2ThroughPclConversionsMatchesOurReaderAndWriter) {
  const PointCloud cloud = someCloud();
  std_msgs::Header header;
  header.frame_id = "velo_link";
  header.stamp = ros::Time(1317021000, 5000);
  // Written by pcl::toROSMsg, read by our reader.
  pcl::PointCloud<pcl::PointXYZ> p = toPcl(cloud);
  pcl_conversions::toPCL(header, p.header);
  const sensor_msgs::PointCloud2 from_pcl = toMessage(p);
  EXPECT_EQ(from_pcl.header.frame_id, "velo_link");
  EXPECT_EQ(from_pcl.header.stamp, header.stamp);
  PointCloud ours;
  ASSERT_TRUE(fromMessage(from_pcl, ours, nullptr).ok());
  ASSERT_EQ(ours.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    EXPECT_LT((ours[i] - cloud[i]).norm(), 1e-5);
  // Written by us, read by pcl::fromROSMsg.
  const pcl::PointCloud<pcl::PointXYZ> theirs = pclFromMessage(toMessage(cloud, header));
  ASSERT_EQ(theirs.size(), cloud.size());
  EXPECT_EQ(theirs.header.frame_id, "velo_link");
  for (std::size_t i = 0; i < cloud.size(); ++i)
    EXPECT_LT((fromPcl(theirs)[i] - cloud[i]).norm(), 1e-5);
  sensor_msgs::PointCloud2 no_z = toMessage(cloud, header);
  no_z.fields.pop_back();
  EXPECT_THROW(pclFromMessage(no_z), InvalidInput);
}

}  // namespace
}  // namespace lidar_completion

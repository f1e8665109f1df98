// sensor_msgs/PointCloud2 <-> clouds and object boxes <-> pose and size (ros/cloud_conversion.h),
// without a roscore: every layout a driver may send, and every way a message can be wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "lidar_completion/ros/cloud_conversion.h"

namespace lidar_completion {
namespace {

using sensor_msgs::PointField;

PointCloud someCloud(std::size_t n = 40) {
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i)
    c.emplace_back(0.25 * i, std::sin(0.1 * i) * 3, -1.5 + 0.01 * i);
  return c;
}

PointField field(const std::string& name, std::uint32_t offset, std::uint8_t type) {
  PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

/// An organised cloud as some drivers send it: FLOAT64 x y z at offsets 8, 24, 16 inside a
/// 40-byte point with an int32 ring and a FLOAT32 intensity around them.
sensor_msgs::PointCloud2 paddedFloat64Cloud(const PointCloud& points, std::uint32_t height) {
  sensor_msgs::PointCloud2 msg;
  msg.height = height;
  msg.width = static_cast<std::uint32_t>(points.size()) / height;
  msg.point_step = 40;
  msg.row_step = msg.point_step * msg.width;
  msg.fields = {field("ring", 0, PointField::INT32), field("x", 8, PointField::FLOAT64),
                field("z", 16, PointField::FLOAT64), field("y", 24, PointField::FLOAT64),
                field("intensity", 32, PointField::FLOAT32)};
  msg.data.assign(points.size() * msg.point_step, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint8_t* record = msg.data.data() + i * msg.point_step;
    const double x = points[i].x(), y = points[i].y(), z = points[i].z();
    const float intensity = 0.5f + static_cast<float>(i);
    std::memcpy(record + 8, &x, 8);
    std::memcpy(record + 16, &z, 8);
    std::memcpy(record + 24, &y, 8);
    std::memcpy(record + 32, &intensity, 4);
  }
  return msg;
}

CloudConversion convert(const sensor_msgs::PointCloud2& msg, const CloudLimits& limits = {}) {
  PointCloud points = someCloud(3);  // must be cleared on every error
  std::vector<float> intensity(3, 1.0f);
  const CloudConversion r = fromMessage(msg, points, &intensity, limits);
  if (!r.ok()) {
    EXPECT_TRUE(points.empty()) << r.reason;
    EXPECT_TRUE(intensity.empty()) << r.reason;
  }
  return r;
}

TEST(CloudConversion, RoundTripKeepsPointsToFloatPrecisionAndTheIntensity) {
  const PointCloud cloud = someCloud();
  std::vector<float> intensity(cloud.size());
  for (std::size_t i = 0; i < intensity.size(); ++i)
    intensity[i] = 0.01f * static_cast<float>(i);
  std_msgs::Header header;
  header.frame_id = "velodyne";
  header.stamp = ros::Time(12, 345);
  const sensor_msgs::PointCloud2 msg = toMessage(cloud, header, &intensity);
  EXPECT_EQ(msg.header.frame_id, "velodyne");
  EXPECT_EQ(msg.header.stamp, header.stamp);
  EXPECT_EQ(msg.point_step, 16u);
  EXPECT_EQ(msg.width, cloud.size());
  EXPECT_EQ(msg.height, 1u);
  PointCloud back;
  std::vector<float> read;
  ASSERT_TRUE(fromMessage(msg, back, &read).ok());
  ASSERT_EQ(back.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(back[i][c], static_cast<double>(static_cast<float>(cloud[i][c])));
  }
  EXPECT_EQ(read, intensity);
  // Without intensity: x y z only, and a reader asking for intensity gets zeros.
  const sensor_msgs::PointCloud2 plain = toMessage(cloud, header);
  EXPECT_EQ(plain.point_step, 12u);
  ASSERT_TRUE(fromMessage(plain, back, &read).ok());
  EXPECT_EQ(read, std::vector<float>(cloud.size(), 0.0f));
  // The kept-measured-points flag travels under its own name.
  const sensor_msgs::PointCloud2 flagged = toMessage(cloud, header, &intensity, "measured");
  ASSERT_EQ(flagged.fields.size(), 4u);
  EXPECT_EQ(flagged.fields[3].name, "measured");
}

TEST(CloudConversion, ExtraFieldsFollowXyzInOrderAndAMisfitIsLeftOut) {
  const PointCloud cloud = someCloud(5);
  const std::vector<float> a = {1, 2, 3, 4, 5}, b = {0.5f, 0.25f, 0.125f, 0, -1}, wrong = {7};
  const sensor_msgs::PointCloud2 msg =
      toMessage(cloud, std_msgs::Header(), {{"measured", a}, {"odd", wrong}, {"seen", b}});
  ASSERT_EQ(msg.fields.size(), 5u);
  EXPECT_EQ(msg.fields[3].name, "measured");
  EXPECT_EQ(msg.fields[4].name, "seen");
  EXPECT_EQ(msg.fields[4].offset, 16u);
  ASSERT_EQ(msg.point_step, 20u);
  ASSERT_EQ(msg.data.size(), 5u * 20u);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    float v[5];
    std::memcpy(v, msg.data.data() + i * 20, sizeof v);
    EXPECT_EQ(v[0], static_cast<float>(cloud[i].x()));
    EXPECT_EQ(v[3], a[i]);
    EXPECT_EQ(v[4], b[i]);
  }
  PointCloud back;
  ASSERT_TRUE(fromMessage(msg, back, nullptr).ok());
  EXPECT_EQ(back.size(), cloud.size());
}

TEST(CloudConversion, OrganisedFloat64FieldsAtAnyOffsetAreRead) {
  const PointCloud cloud = someCloud(24);
  const sensor_msgs::PointCloud2 msg = paddedFloat64Cloud(cloud, 4);
  PointCloud back;
  std::vector<float> intensity;
  const CloudConversion r = fromMessage(msg, back, &intensity);
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_EQ(back.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(back[i], cloud[i]) << i;  // FLOAT64 is copied exactly
    EXPECT_EQ(intensity[i], 0.5f + static_cast<float>(i));
  }
  // An intensity field at an offset near 2^32: offset + 4 must not wrap into the point (a fuzzing
  // finding: the reader copied from 4 GB past the data).
  sensor_msgs::PointCloud2 far = msg;
  far.fields[4].offset = std::numeric_limits<std::uint32_t>::max() - 2;
  ASSERT_TRUE(fromMessage(far, back, &intensity).ok());
  EXPECT_EQ(intensity, std::vector<float>(cloud.size(), 0.0f));
  // Intensity of another type is not guessed at: zeros.
  sensor_msgs::PointCloud2 other = msg;
  other.fields[4].datatype = PointField::UINT16;
  ASSERT_TRUE(fromMessage(other, back, &intensity).ok());
  EXPECT_EQ(intensity, std::vector<float>(cloud.size(), 0.0f));
}

TEST(CloudConversion, EveryMalformedLayoutIsNamed) {
  const sensor_msgs::PointCloud2 good = toMessage(someCloud(), std_msgs::Header());
  struct Case {
    const char* what;
    void (*mutate)(sensor_msgs::PointCloud2&);
    CloudError error;
    const char* fragment;
  };
  const std::vector<Case> cases{
      {"no z", [](auto& m) { m.fields.pop_back(); }, CloudError::missing_field, "no 'z'"},
      {"int16 x", [](auto& m) { m.fields[0].datatype = PointField::INT16; },
       CloudError::wrong_datatype, "datatype 3"},
      {"y beyond the point", [](auto& m) { m.fields[1].offset = 10; }, CloudError::wrong_datatype,
       "outside point_step"},
      {"big-endian", [](auto& m) { m.is_bigendian = true; }, CloudError::wrong_datatype,
       "big-endian"},
      {"truncated data", [](auto& m) { m.data.resize(m.data.size() - 5); },
       CloudError::size_mismatch, "data size"},
      {"width too large", [](auto& m) { m.width += 1; }, CloudError::size_mismatch, "data size"},
      {"empty", [](auto& m) { m.width = 0, m.data.clear(); }, CloudError::empty, "no points"},
  };
  for (const auto& c : cases) {
    sensor_msgs::PointCloud2 msg = good;
    c.mutate(msg);
    const CloudConversion r = convert(msg);
    EXPECT_EQ(r.error, c.error) << c.what << ": " << r.reason;
    EXPECT_NE(r.reason.find(c.fragment), std::string::npos) << c.what << ": " << r.reason;
    EXPECT_STRNE(cloudErrorName(r.error), "unknown");
  }
}

TEST(CloudConversion, SizeArithmeticThatWrapsIsASizeMismatch) {
  // 2^32 - 1 x 2^32 - 1 points of 2^31 bytes: width x height x point_step wraps 64 bits; a
  // reader that multiplies blindly would read far past the 12 bytes that are there.
  sensor_msgs::PointCloud2 msg = toMessage(someCloud(1), std_msgs::Header());
  msg.width = msg.height = std::numeric_limits<std::uint32_t>::max();
  msg.point_step = 1u << 31;
  const CloudLimits unlimited{1, std::numeric_limits<std::size_t>::max()};
  CloudConversion r = convert(msg, unlimited);
  EXPECT_EQ(r.error, CloudError::size_mismatch) << r.reason;
  EXPECT_NE(r.reason.find("overflows"), std::string::npos) << r.reason;
  // A product that wraps to exactly the data size: 2^62 points of 4 bytes = 2^64, 0 mod 2^64.
  msg.width = msg.height = 1u << 31;
  msg.point_step = 4;
  msg.data.clear();
  msg.fields = {field("x", 0, PointField::FLOAT32), field("y", 0, PointField::FLOAT32),
                field("z", 0, PointField::FLOAT32)};
  r = convert(msg, unlimited);
  EXPECT_EQ(r.error, CloudError::size_mismatch) << r.reason;
  EXPECT_NE(r.reason.find("overflows"), std::string::npos) << r.reason;
}

TEST(CloudConversion, PointLimitsAndNonFiniteCoordinates) {
  const sensor_msgs::PointCloud2 msg = toMessage(someCloud(40), std_msgs::Header());
  CloudConversion r = convert(msg, {41, 100});
  EXPECT_EQ(r.error, CloudError::too_few_points);
  EXPECT_NE(r.reason.find("need at least 41"), std::string::npos) << r.reason;
  r = convert(msg, {1, 39});
  EXPECT_EQ(r.error, CloudError::too_many_points);
  EXPECT_NE(r.reason.find("limit is 39"), std::string::npos) << r.reason;
  EXPECT_TRUE(convert(msg, {40, 40}).ok());
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e39}) {
    PointCloud cloud = someCloud(24);
    cloud[17].y() = bad;
    const bool float64 = std::isfinite(bad);  // 1e39 only fits a FLOAT64 field
    const sensor_msgs::PointCloud2 m =
        float64 ? paddedFloat64Cloud(cloud, 1) : toMessage(cloud, std_msgs::Header());
    r = convert(m);
    EXPECT_EQ(r.error, CloudError::non_finite) << bad;
    EXPECT_NE(r.reason.find("point 17"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("'y'"), std::string::npos) << r.reason;
    if (float64) {
      EXPECT_NE(r.reason.find("FLOAT32's range"), std::string::npos) << r.reason;
    }
  }
}

TEST(BoxMessages, PoseAndSizeRoundTripAndABadQuaternionIsNotFinite) {
  OrientedBox box;
  box.center = Eigen::Vector3d(12.5, -3.25, 0.8);
  box.length = 4.4, box.width = 1.8, box.height = 1.5;
  for (const double yaw : {0.0, 0.7, -2.9, M_PI - 1e-9}) {
    box.yaw = yaw;
    geometry_msgs::Pose pose;
    geometry_msgs::Vector3 size;
    boxToMessage(box, pose, size);
    EXPECT_NEAR(std::hypot(std::hypot(pose.orientation.x, pose.orientation.y),
                           std::hypot(pose.orientation.z, pose.orientation.w)),
                1.0, 1e-12);
    const OrientedBox back = boxFromMessage(pose, size);
    EXPECT_EQ(back.center, box.center);
    EXPECT_EQ(back.length, box.length);
    EXPECT_EQ(back.width, box.width);
    EXPECT_EQ(back.height, box.height);
    EXPECT_NEAR(back.yaw, yaw, 1e-9);
    EXPECT_TRUE(back.usable());
  }
  geometry_msgs::Quaternion q;
  q.x = q.y = 0;
  q.z = std::sin(0.3);
  q.w = std::cos(0.3);
  EXPECT_NEAR(yawOf(q), 0.6, 1e-12);
  q.w = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(yawOf(q)));
  geometry_msgs::Pose pose;
  pose.orientation = q;
  geometry_msgs::Vector3 size;
  size.x = size.y = size.z = 1;
  EXPECT_FALSE(boxFromMessage(pose, size).usable());  // the pipeline reports it as bad_box
}

}  // namespace
}  // namespace lidar_completion

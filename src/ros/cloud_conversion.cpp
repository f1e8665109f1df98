#include "lidar_completion/ros/cloud_conversion.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace lidar_completion {

const char* cloudErrorName(CloudError error) {
  switch (error) {
    case CloudError::none:
      return "ok";
    case CloudError::empty:
      return "empty";
    case CloudError::missing_field:
      return "missing_field";
    case CloudError::wrong_datatype:
      return "wrong_datatype";
    case CloudError::size_mismatch:
      return "size_mismatch";
    case CloudError::non_finite:
      return "non_finite";
    case CloudError::too_few_points:
      return "too_few_points";
    case CloudError::too_many_points:
      return "too_many_points";
  }
  return "unknown";
}

CloudConversion fromMessage(const sensor_msgs::PointCloud2& msg, PointCloud& points,
                            std::vector<float>* intensity, const CloudLimits& limits) {
  points.clear();
  if (intensity)
    intensity->clear();
  const sensor_msgs::PointField* xyz[3] = {nullptr, nullptr, nullptr};
  const sensor_msgs::PointField* reflectance = nullptr;
  const char* names[3] = {"x", "y", "z"};
  for (const auto& f : msg.fields) {
    for (int c = 0; c < 3; ++c) {
      if (f.name == names[c])
        xyz[c] = &f;
    }
    if (f.name == "intensity" && f.datatype == sensor_msgs::PointField::FLOAT32)
      reflectance = &f;
  }
  for (int c = 0; c < 3; ++c) {
    if (!xyz[c])
      return {CloudError::missing_field, std::string("no '") + names[c] + "' field"};
    const auto type = xyz[c]->datatype;
    if (type != sensor_msgs::PointField::FLOAT32 && type != sensor_msgs::PointField::FLOAT64) {
      return {CloudError::wrong_datatype, std::string("field '") + names[c] + "' has datatype " +
                                              std::to_string(type) +
                                              ", need FLOAT32 (7) or FLOAT64 (8)"};
    }
    const std::size_t width = type == sensor_msgs::PointField::FLOAT32 ? 4 : 8;
    if (xyz[c]->offset + width > msg.point_step) {
      return {CloudError::wrong_datatype,
              std::string("field '") + names[c] + "' at offset " + std::to_string(xyz[c]->offset) +
                  " lies outside point_step " + std::to_string(msg.point_step)};
    }
  }
  if (msg.is_bigendian)
    return {CloudError::wrong_datatype, "big-endian clouds are not supported"};
  const std::size_t count = static_cast<std::size_t>(msg.width) * msg.height;  // < 2^64
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(count, static_cast<std::size_t>(msg.point_step), &bytes)) {
    return {CloudError::size_mismatch, "width x height x point_step = " + std::to_string(count) +
                                           " x " + std::to_string(msg.point_step) +
                                           " overflows (data size " +
                                           std::to_string(msg.data.size()) + ")"};
  }
  if (bytes != msg.data.size()) {
    return {CloudError::size_mismatch, "width x height x point_step = " + std::to_string(count) +
                                           " x " + std::to_string(msg.point_step) +
                                           " != data size " + std::to_string(msg.data.size())};
  }
  if (count == 0)
    return {CloudError::empty, "the cloud has no points"};
  if (count < limits.min_points) {
    return {CloudError::too_few_points,
            std::to_string(count) + " points, need at least " + std::to_string(limits.min_points)};
  }
  if (count > limits.max_points) {
    return {CloudError::too_many_points,
            std::to_string(count) + " points, the limit is " + std::to_string(limits.max_points)};
  }
  points.resize(count);
  if (intensity)
    intensity->assign(count, 0.0f);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* record = msg.data.data() + i * msg.point_step;
    for (int c = 0; c < 3; ++c) {
      double v;
      if (xyz[c]->datatype == sensor_msgs::PointField::FLOAT32) {
        float f;
        std::memcpy(&f, record + xyz[c]->offset, 4);
        v = f;
      } else {
        std::memcpy(&v, record + xyz[c]->offset, 8);
      }
      // Beyond FLOAT32's range is as unusable as Inf: every output and the network are FLOAT32.
      if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max()) {
        points.clear();
        if (intensity)
          intensity->clear();
        return {CloudError::non_finite, "point " + std::to_string(i) + " has a non-finite '" +
                                            names[c] + "'" +
                                            (std::isfinite(v) ? " (beyond FLOAT32's range)" : "")};
      }
      points[i][c] = v;
    }
    // In 64 bits: offset + 4 in the field's uint32 wraps for an offset near 2^32 (a fuzzing
    // finding: it read far outside the point).
    if (intensity && reflectance &&
        static_cast<std::size_t>(reflectance->offset) + 4 <= msg.point_step) {
      std::memcpy(&(*intensity)[i], record + reflectance->offset, 4);
    }
  }
  return {};
}

sensor_msgs::PointCloud2 toMessage(const PointCloud& points, const std_msgs::Header& header,
                                   const std::vector<float>* intensity, const char* field) {
  if (!intensity)
    return toMessage(points, header, std::vector<ExtraField>{});
  return toMessage(points, header, std::vector<ExtraField>{{field, *intensity}});
}

sensor_msgs::PointCloud2 toMessage(const PointCloud& points, const std_msgs::Header& header,
                                   const std::vector<ExtraField>& extra) {
  std::vector<const ExtraField*> fields;
  for (const auto& f : extra) {
    if (f.values.size() == points.size())
      fields.push_back(&f);
  }
  sensor_msgs::PointCloud2 msg;
  msg.header = header;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(points.size());
  std::vector<std::string> names = {"x", "y", "z"};
  for (const ExtraField* f : fields)
    names.push_back(f->name);
  for (std::uint32_t i = 0; i < names.size(); ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    msg.fields.push_back(f);
  }
  msg.point_step = static_cast<std::uint32_t>(4 * names.size());
  msg.row_step = msg.point_step * msg.width;
  msg.is_bigendian = false;
  msg.is_dense = true;
  msg.data.resize(msg.row_step);
  std::vector<float> record(names.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    record[0] = static_cast<float>(points[i].x());
    record[1] = static_cast<float>(points[i].y());
    record[2] = static_cast<float>(points[i].z());
    for (std::size_t k = 0; k < fields.size(); ++k)
      record[3 + k] = fields[k]->values[i];
    std::memcpy(msg.data.data() + i * msg.point_step, record.data(), msg.point_step);
  }
  return msg;
}

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

OrientedBox boxFromMessage(const geometry_msgs::Pose& pose, const geometry_msgs::Vector3& size) {
  OrientedBox box;
  box.center = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  box.yaw = yawOf(pose.orientation);
  box.length = size.x;
  box.width = size.y;
  box.height = size.z;
  return box;
}

void boxToMessage(const OrientedBox& box, geometry_msgs::Pose& pose, geometry_msgs::Vector3& size) {
  pose.position.x = box.center.x();
  pose.position.y = box.center.y();
  pose.position.z = box.center.z();
  pose.orientation.x = pose.orientation.y = 0;
  pose.orientation.z = std::sin(box.yaw / 2);
  pose.orientation.w = std::cos(box.yaw / 2);
  size.x = box.length;
  size.y = box.width;
  size.z = box.height;
}

}  // namespace lidar_completion

#pragma once
/// ROS messages <-> core types: sensor_msgs/PointCloud2 <-> point clouds, with the validation a
/// perception node needs (x/y/z present as FLOAT32 or FLOAT64 at any offset inside the point,
/// data size consistent with width x height x point_step, finite coordinates, point counts
/// within limits), and object boxes <-> geometry_msgs pose and size.

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Vector3.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>
#include <vector>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

enum class CloudError {
  none,
  empty,           ///< no points
  missing_field,   ///< no x, y or z
  wrong_datatype,  ///< x/y/z not FLOAT32/FLOAT64, or a field outside point_step
  size_mismatch,   ///< data.size() != width * height * point_step
  non_finite,      ///< a NaN or Inf coordinate, or one beyond FLOAT32's range (FLOAT64 input)
  too_few_points,
  too_many_points,
};
/// Short stable name for logs and diagnostics ("empty", "missing_field", ...).
const char* cloudErrorName(CloudError error);

struct CloudLimits {
  std::size_t min_points = 1;
  std::size_t max_points = 500000;
};

struct CloudConversion {
  CloudError error = CloudError::none;
  std::string reason;  ///< human-readable, names the field or the sizes
  bool ok() const { return error == CloudError::none; }
};

/// Converts `msg` into `points` (and `intensity` when given and the cloud has such a FLOAT32
/// field; else filled with 0). Never throws on bad input: the result says what is wrong.
CloudConversion fromMessage(const sensor_msgs::PointCloud2& msg, PointCloud& points,
                            std::vector<float>* intensity, const CloudLimits& limits = {});

/// An unorganised cloud with x y z (and a fourth per-point value when given, named `field`:
/// intensity, or `measured` for kept measured points) as FLOAT32, point_step 12 or 16.
sensor_msgs::PointCloud2 toMessage(const PointCloud& points, const std_msgs::Header& header,
                                   const std::vector<float>* intensity = nullptr,
                                   const char* field = "intensity");

/// x y z, then each extra field (core/io.h) in order, all FLOAT32, point_step 12 + 4 per field; a
/// field whose values do not number the points is left out.
sensor_msgs::PointCloud2 toMessage(const PointCloud& points, const std_msgs::Header& header,
                                   const std::vector<ExtraField>& extra);

/// Yaw of a quaternion about z (the box heading); NaN for a non-finite quaternion.
double yawOf(const geometry_msgs::Quaternion& q);
/// An upright box from a pose (centre, yaw about z) and a size (length, width, height): values
/// are copied as they are; CompletionPipeline refuses a zero or non-finite one (bad_box).
OrientedBox boxFromMessage(const geometry_msgs::Pose& pose, const geometry_msgs::Vector3& size);
void boxToMessage(const OrientedBox& box, geometry_msgs::Pose& pose, geometry_msgs::Vector3& size);

}  // namespace lidar_completion

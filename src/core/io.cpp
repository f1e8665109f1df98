#include "lidar_completion/core/io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

namespace lidar_completion {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

double readScalar(const std::uint8_t* p, std::uint8_t datatype) {
  if (datatype == pcl::PCLPointField::FLOAT32) {
    float v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  double v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

PointCloud toPointCloud(const pcl::PCLPointCloud2& blob, const std::string& path) {
  const pcl::PCLPointField* fields[3] = {nullptr, nullptr, nullptr};
  const char* names[3] = {"x", "y", "z"};
  for (const auto& field : blob.fields) {
    for (int c = 0; c < 3; ++c) {
      if (field.name == names[c]) fields[c] = &field;
    }
  }
  for (int c = 0; c < 3; ++c) {
    if (!fields[c]) {
      throw PointCloudIoError(path + ": no '" + names[c] + "' field (need x, y and z)");
    }
    const auto type = fields[c]->datatype;
    if (type != pcl::PCLPointField::FLOAT32 && type != pcl::PCLPointField::FLOAT64) {
      throw PointCloudIoError(path + ": field '" + names[c] +
                              "' must be FLOAT32 or FLOAT64 (PCD type F, size 4 or 8)");
    }
    const std::size_t width = type == pcl::PCLPointField::FLOAT32 ? 4 : 8;
    if (fields[c]->offset + width > blob.point_step) {
      throw PointCloudIoError(path + ": field '" + names[c] + "' lies outside the point record");
    }
  }
  const std::size_t count = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.data.size() < count * blob.point_step) {
    throw PointCloudIoError(path + ": truncated data (" + std::to_string(blob.data.size()) +
                            " bytes for " + std::to_string(count) + " points of " +
                            std::to_string(blob.point_step) + " bytes)");
  }
  PointCloud cloud(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* record = blob.data.data() + i * blob.point_step;
    for (int c = 0; c < 3; ++c) {
      cloud[i][c] = readScalar(record + fields[c]->offset, fields[c]->datatype);
    }
  }
  return cloud;
}

}  // namespace

PointCloud loadPointCloud(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw PointCloudIoError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) {
    throw PointCloudIoError(path + ": is a directory, expected a .pcd or .ply file");
  }
  if (std::filesystem::file_size(path, ec) == 0) throw PointCloudIoError(path + ": file is empty");
  const std::string ext = lowerExtension(path);
  pcl::PCLPointCloud2 blob;
  int status = -1;
  try {
    if (ext == ".pcd") {
      pcl::PCDReader reader;
      status = reader.read(path, blob);
    } else if (ext == ".ply") {
      pcl::PLYReader reader;
      status = reader.read(path, blob);
    } else {
      throw PointCloudIoError(path + ": unknown extension '" + ext + "' (expected .pcd or .ply)");
    }
  } catch (const PointCloudIoError&) {
    throw;
  } catch (const std::exception& e) {
    throw PointCloudIoError(path + ": malformed " + ext.substr(1) + " file (" + e.what() + ")");
  }
  if (status < 0) {
    throw PointCloudIoError(path + ": malformed or unreadable " + ext.substr(1) +
                            " file (PCL reader status " + std::to_string(status) + ")");
  }
  return toPointCloud(blob, path);
}

void savePointCloud(const std::string& path, const PointCloud& cloud, bool ascii) {
  pcl::PointCloud<pcl::PointXYZ> out;
  out.reserve(cloud.size());
  for (const auto& p : cloud) {
    out.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                static_cast<float>(p.z())));
  }
  const std::string ext = lowerExtension(path);
  int status = -1;
  if (cloud.empty()) {
    throw PointCloudIoError(path + ": refusing to write an empty cloud");
  } else if (ext == ".pcd") {
    status = ascii ? pcl::io::savePCDFileASCII(path, out) : pcl::io::savePCDFileBinary(path, out);
  } else if (ext == ".ply") {
    pcl::PLYWriter writer;
    status = writer.write(path, out, !ascii);
  } else {
    throw PointCloudIoError(path + ": unknown extension '" + ext + "' (expected .pcd or .ply)");
  }
  if (status < 0) throw PointCloudIoError(path + ": could not write the file");
}

PointCloud dropZeroPadding(const PointCloud& cloud) {
  PointCloud kept;
  kept.reserve(cloud.size());
  for (const auto& p : cloud) {
    if (!(p.x() == 0.0 && p.y() == 0.0 && p.z() == 0.0)) kept.push_back(p);
  }
  return kept;
}

}  // namespace lidar_completion

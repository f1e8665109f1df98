#pragma once
/// Point cloud files: PCD (ascii, binary, binary_compressed) and PLY (ascii and binary).

#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

/// A file that cannot be read or written; the message names the file and the problem.
class PointCloudIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A path's extension in lower case, with its dot (".pcd"; "" without one): how loaders choose
/// the format.
std::string lowerExtension(const std::string& path);

/// Reads x, y, z (FLOAT32 or FLOAT64 fields) of every point. Points whose coordinates are all
/// exactly zero are kept (use dropZeroPadding for loaders that pad). Throws PointCloudIoError when
/// the file is missing, unreadable, malformed, of an unknown extension, or has no x/y/z fields.
PointCloud loadPointCloud(const std::string& path);

/// One float32 value per point, written after x y z (a label such as `measured`).
struct ExtraField {
  std::string name;           ///< a PCD/PLY field name: letters, digits and '_'
  std::vector<float> values;  ///< one per point
};

/// Writes a PCD (binary unless `ascii`) or, by extension, a PLY file with float32 x y z (and
/// `extra` when given; its size must match the cloud's).
void savePointCloud(const std::string& path, const PointCloud& cloud, bool ascii = false,
                    const ExtraField* extra = nullptr);
/// The same with any number of extra fields, written in order after x y z; names must be
/// distinct and not x, y or z (PointCloudIoError otherwise).
void savePointCloud(const std::string& path, const PointCloud& cloud,
                    const std::vector<ExtraField>& extra, bool ascii = false);

/// Removes points at exactly (0, 0, 0): the zero padding of PCN-style loaders.
PointCloud dropZeroPadding(const PointCloud& cloud);

/// Writes `contents` to a temporary file beside `path` (named with this process's id) and
/// renames it over `path`: another process reading `path` sees the old file or the new one,
/// never half of one (a data set index rewritten while a training run opens it). Throws
/// std::runtime_error naming the path when the write fails; the temporary file is removed.
void writeFileAtomically(const std::string& path, const std::string& contents);

}  // namespace lidar_completion

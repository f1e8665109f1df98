#include "fuzz_targets.h"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Vector3.h>
#include <sensor_msgs/PointCloud2.h>
#include <yaml-cpp/yaml.h>

#include "lidar_completion/core/io.h"
#include "lidar_completion/model/manifest.h"
#include "lidar_completion/ros/cloud_conversion.h"
#include "lidar_completion/sim/kitti.h"
#include "lidar_completion/sim/lidar.h"
#include "lidar_completion/train/train_config.h"

namespace lidar_completion::fuzz {
namespace {

// The documented errors of each reader: bad input must end in one of these, with a message.
template <typename Error, typename Call>
void expectOnly(Call call) {
  try {
    call();
  } catch (const Error& e) {
    if (std::string(e.what()).empty())
      throw std::logic_error("an error without a message");
  }
}

void pointCloud(const std::string& path) {
  expectOnly<PointCloudIoError>([&] { loadPointCloud(path); });
}
void kittiVelodyne(const std::string& path) {
  expectOnly<KittiFormatError>([&] { readKittiVelodyne(path); });
}
void kittiTimestamps(const std::string& path) {
  expectOnly<KittiFormatError>([&] { readKittiTimestamps(path); });
}
void kittiCalibration(const std::string& path) {
  expectOnly<KittiFormatError>([&] { readKittiRigidCalibration(path); });
}
void kittiTracklets(const std::string& path) {
  expectOnly<KittiFormatError>([&] { readKittiTracklets(path); });
}
void boxCorners(const std::string& path) {
  expectOnly<KittiFormatError>([&] { readBoxCorners(path); });
}
void laserCalibration(const std::string& path) {
  expectOnly<std::runtime_error>([&] { loadLaserCalibration(path); });
}
void modelManifest(const std::string& path) {
  expectOnly<ModelError>([&] { ModelManifest::load(path); });
}

/// Message targets decode the input structurally instead of with roscpp's deserialiser: that
/// one resizes an array to the length the bytes claim before reading it, so a lying length makes
/// it allocate gigabytes before any callback runs (roscpp's code, outside this package; roscpp
/// drops messages over 1 GB). The decoder gives the nodes' code every message roscpp can
/// deliver: any field list, sizes, steps and data.
class Decoder {
 public:
  explicit Decoder(std::vector<std::uint8_t> bytes) : bytes_(std::move(bytes)) {}
  template <typename T>
  T next() {
    T v{};
    const std::size_t n = std::min(sizeof(T), bytes_.size() - at_);
    if (n > 0)  // past the end: zeros
      std::memcpy(&v, bytes_.data() + at_, n);
    at_ += n;
    return v;
  }
  std::vector<std::uint8_t> take(std::size_t n) {
    n = std::min(n, bytes_.size() - at_);
    std::vector<std::uint8_t> out(bytes_.begin() + static_cast<std::ptrdiff_t>(at_),
                                  bytes_.begin() + static_cast<std::ptrdiff_t>(at_ + n));
    at_ += n;
    return out;
  }
  std::size_t left() const { return bytes_.size() - at_; }

 private:
  std::vector<std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

std::vector<std::uint8_t> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const char* const kFieldNames[] = {"x", "y", "z", "intensity", "rgb", "", "measured", "xx"};

/// u8 field count (up to 8), per field u8 name index, u32 offset, u8 datatype, u32 count; then
/// u32 width, height, point_step, row_step, u8 big-endian, u8 dense, u32 data length, the data.
sensor_msgs::PointCloud2 decodeCloud(Decoder& d) {
  sensor_msgs::PointCloud2 msg;
  const int fields = d.next<std::uint8_t>() % 9;
  for (int k = 0; k < fields; ++k) {
    sensor_msgs::PointField f;
    f.name = kFieldNames[d.next<std::uint8_t>() % 8];
    f.offset = d.next<std::uint32_t>();
    f.datatype = d.next<std::uint8_t>();
    f.count = d.next<std::uint32_t>();
    msg.fields.push_back(f);
  }
  msg.width = d.next<std::uint32_t>();
  msg.height = d.next<std::uint32_t>();
  msg.point_step = d.next<std::uint32_t>();
  msg.row_step = d.next<std::uint32_t>();
  msg.is_bigendian = d.next<std::uint8_t>() & 1;
  msg.is_dense = d.next<std::uint8_t>() & 1;
  msg.data = d.take(d.next<std::uint32_t>());
  return msg;
}

void encodeCloud(const sensor_msgs::PointCloud2& msg, std::vector<std::uint8_t>& out) {
  auto put = [&](const auto& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out.insert(out.end(), p, p + sizeof(v));
  };
  put(static_cast<std::uint8_t>(msg.fields.size()));
  for (const auto& f : msg.fields) {
    std::uint8_t name = 0;
    while (name < 7 && f.name != kFieldNames[name])
      ++name;
    put(name);
    put(f.offset);
    put(f.datatype);
    put(f.count);
  }
  put(msg.width);
  put(msg.height);
  put(msg.point_step);
  put(msg.row_step);
  put(msg.is_bigendian);
  put(msg.is_dense);
  put(static_cast<std::uint32_t>(msg.data.size()));
  out.insert(out.end(), msg.data.begin(), msg.data.end());
}

/// What the nodes do with a cloud: fromMessage never throws; a cloud it accepts is finite, has
/// width x height points within the limits, and round-trips through toMessage.
void convertCloud(const sensor_msgs::PointCloud2& msg) {
  PointCloud points;
  std::vector<float> intensity;
  CloudLimits limits;
  limits.max_points = 100000;
  const CloudConversion c = fromMessage(msg, points, &intensity, limits);
  if (!c.ok()) {
    if (c.reason.empty())
      throw std::logic_error("a refused cloud without a reason");
    return;
  }
  if (points.size() != static_cast<std::size_t>(msg.width) * msg.height ||
      intensity.size() != points.size() || points.size() > limits.max_points)
    throw std::logic_error("an accepted cloud of the wrong size");
  for (const auto& p : points) {
    if (!p.allFinite())
      throw std::logic_error("an accepted cloud with a non-finite point");
  }
  PointCloud again;
  if (!fromMessage(toMessage(points, msg.header, &intensity), again, nullptr, limits).ok() ||
      again.size() != points.size())
    throw std::logic_error("an accepted cloud does not round-trip");
}

void pointCloud2(const std::string& path) {
  Decoder d(readAll(path));
  convertCloud(decodeCloud(d));
}

/// The completion node's intake of a SegmentedObjectArray: every object's cloud converted and
/// its box read; a box the pipeline accepts (positive finite size and pose) gives a canonical
/// frame, or InvalidInput, never another error.
/// The ten doubles of an object's box in the targets' encoding: pose position, orientation, size.
std::array<double*, 10> boxFields(geometry_msgs::Pose& pose, geometry_msgs::Vector3& size) {
  return {&pose.position.x,
          &pose.position.y,
          &pose.position.z,
          &pose.orientation.x,
          &pose.orientation.y,
          &pose.orientation.z,
          &pose.orientation.w,
          &size.x,
          &size.y,
          &size.z};
}

/// u8 object count (up to 4), per object the box (7 pose and 3 size doubles) and a cloud.
void segmentedObjects(const std::string& path) {
  Decoder d(readAll(path));
  const int objects = d.next<std::uint8_t>() % 5;
  for (int k = 0; k < objects && d.left() > 0; ++k) {
    geometry_msgs::Pose pose;
    geometry_msgs::Vector3 size;
    for (double* v : boxFields(pose, size))
      *v = d.next<double>();
    convertCloud(decodeCloud(d));
    const OrientedBox box = boxFromMessage(pose, size);
    if (!box.usable())
      continue;  // bad_box
    expectOnly<InvalidInput>([&] {
      const CanonicalFrame frame = CanonicalFrame::fromBox(box);
      frame.toCanonical(PointCloud{box.center});
    });
  }
}

/// A training config file (`lidar_completion train --config`): std::invalid_argument naming the
/// key is its documented error (a loss or network error included).
void trainConfig(const std::string& path) {
  expectOnly<std::invalid_argument>([&] { TrainConfig::fromYaml(path); });
}

/// A loss as the CLI takes it (line 1 the name, line 2 the reduction, then key=value lines), and
/// the same text as the YAML `loss:` map of a training config.
void lossSpec(const std::string& path) {
  const std::vector<std::uint8_t> bytes = readAll(path);
  const std::string text(bytes.begin(), bytes.end());
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  lines.resize(std::max<std::size_t>(lines.size(), 2));
  const std::vector<std::string> key_values(lines.begin() + 2, lines.end());
  expectOnly<InvalidLossSpec>([&] { parseLossSpec(lines[0], key_values, lines[1]); });
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return;  // not YAML: the config reader refuses it with the file's name
  }
  expectOnly<InvalidLossSpec>([&] { lossSpecFromYaml(node); });
}

}  // namespace

const std::vector<Target>& targets() {
  static const std::vector<Target> all{{"pcd", ".pcd", pointCloud},
                                       {"ply", ".ply", pointCloud},
                                       {"kitti_bin", ".bin", kittiVelodyne},
                                       {"kitti_timestamps", ".txt", kittiTimestamps},
                                       {"kitti_calibration", ".txt", kittiCalibration},
                                       {"kitti_tracklets", ".xml", kittiTracklets},
                                       {"box_corners", ".txt", boxCorners},
                                       {"laser_calibration", ".json", laserCalibration},
                                       {"model_manifest", ".yaml", modelManifest},
                                       {"pointcloud2", ".bin", pointCloud2},
                                       {"segmented_objects", ".bin", segmentedObjects},
                                       {"train_config", ".yaml", trainConfig},
                                       {"loss_spec", ".txt", lossSpec}};
  return all;
}

const Target* findTarget(const std::string& name) {
  for (const Target& t : targets()) {
    if (name == t.name)
      return &t;
  }
  return nullptr;
}

namespace {

void writeBytes(const std::filesystem::path& file, const std::vector<std::uint8_t>& bytes) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

void writeCloudSeed(const std::filesystem::path& file, const sensor_msgs::PointCloud2& msg) {
  std::vector<std::uint8_t> bytes;
  encodeCloud(msg, bytes);
  writeBytes(file, bytes);
}

}  // namespace

void writeMessageSeeds(const std::string& fuzz_dir) {
  const std::filesystem::path corpus = std::filesystem::path(fuzz_dir) / "corpus";
  PointCloud points{{10.5, -2.0, -1.2}, {10.7, -2.1, -0.9}, {11.0, -1.8, -0.4}};
  const std::vector<float> intensity{0.1f, 0.5f, 0.9f};
  std_msgs::Header header;
  header.frame_id = "velo_link";
  header.stamp = ros::Time(1317021000, 100);
  const sensor_msgs::PointCloud2 cloud = toMessage(points, header, &intensity);
  writeCloudSeed(corpus / "pointcloud2" / "xyzi_float32.bin", cloud);
  writeCloudSeed(corpus / "pointcloud2" / "xyz_float32.bin", toMessage(points, header));
  sensor_msgs::PointCloud2 wide = toMessage(points, header);  // FLOAT64 x y z, as PCL can write
  wide.point_step = 24;
  wide.row_step = 24 * wide.width;
  wide.data.assign(24 * points.size(), 0);
  for (std::size_t k = 0; k < 3; ++k) {
    wide.fields[k].offset = static_cast<std::uint32_t>(8 * k);
    wide.fields[k].datatype = sensor_msgs::PointField::FLOAT64;
  }
  for (std::size_t i = 0; i < points.size(); ++i)
    std::memcpy(wide.data.data() + 24 * i, points[i].data(), 24);
  writeCloudSeed(corpus / "pointcloud2" / "xyz_float64.bin", wide);
  std::vector<std::uint8_t> objects{2};  // two cars
  for (int k = 0; k < 2; ++k) {
    OrientedBox box;
    box.center = Eigen::Vector3d(10.8, -2.0, -0.9);
    box.length = 4.4;
    box.width = 1.8;
    box.height = 1.5;
    box.yaw = 0.3 * k;
    geometry_msgs::Pose pose;
    geometry_msgs::Vector3 size;
    boxToMessage(box, pose, size);
    for (const double* v : boxFields(pose, size)) {
      const auto* p = reinterpret_cast<const std::uint8_t*>(v);
      objects.insert(objects.end(), p, p + sizeof *v);
    }
    encodeCloud(cloud, objects);
  }
  writeBytes(corpus / "segmented_objects" / "two_cars.bin", objects);
}

int runOnce(const Target& target, const std::uint8_t* data, std::size_t size) {
  // tmpfs when there is one: the input is written once per run.
  const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm")
                                        ? "/dev/shm"
                                        : std::filesystem::temp_directory_path();
  const std::string path =
      (dir / ("lc_fuzz_" + std::to_string(::getpid()) + "_" + target.name + target.extension))
          .string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  target.run(path);
  return 0;
}

}  // namespace lidar_completion::fuzz

#include "fuzz_targets.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "lidar_completion/core/io.h"
#include "lidar_completion/model/manifest.h"
#include "lidar_completion/sim/kitti.h"
#include "lidar_completion/sim/lidar.h"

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
                                       {"model_manifest", ".yaml", modelManifest}};
  return all;
}

const Target* findTarget(const std::string& name) {
  for (const Target& t : targets()) {
    if (name == t.name)
      return &t;
  }
  return nullptr;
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

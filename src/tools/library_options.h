#pragma once
// Options shared by the subcommands that use the car mesh library.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "lidar_completion/sim/lidar.h"
#include "lidar_completion/sim/mesh_library.h"

namespace lidar_completion::tools {

struct LibraryOptions {
  std::string catalogue = std::string(LC_PACKAGE_DIR) + "/config/meshes.yaml";
  std::string cache;
  std::vector<std::string> sources, splits;
  bool no_download = false;
};

inline void addLibraryOptions(CLI::App* cmd, LibraryOptions& o) {
  cmd->add_option("--catalogue", o.catalogue, "Reviewed mesh list (default: config/meshes.yaml)");
  cmd->add_option("--cache", o.cache,
                  "Cache for packages and meshes (default ~/.cache/lidar_completion)");
  cmd->add_option(
      "--source", o.sources,
      "Only these mesh sources (flightgear, torcs, opencity, and the opt-in sh3d_scopia, "
      "sh3d_katorlegaz, sh3d_blendswap, ufoai, triggerrally; 'all' for every one; repeatable; "
      "default: "
      "every source not opt-in)");
  cmd->add_option("--split", o.splits, "Only these splits (train, val, test; repeatable)");
  cmd->add_flag("--no-download", o.no_download, "Fail instead of downloading missing packages");
}

inline MeshLibrary loadLibrary(const LibraryOptions& o) {
  MeshLibraryConfig config;
  config.catalogue = o.catalogue;
  config.cache_dir = o.cache;
  config.sources = o.sources;
  config.splits = o.splits;
  config.allow_download = !o.no_download;
  try {
    return MeshLibrary::load(config, &std::cerr);
  } catch (const MeshError& e) {
    throw UserError(e.what());
  }
}

/// Validates a config (std::invalid_argument -> UserError) and reads the LiDAR calibration.
template <typename Config>
std::vector<LaserCalibration> validateAndLoadLasers(const Config& config,
                                                    const std::string& calibration) {
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw UserError(e.what());
  }
  try {
    return loadLaserCalibration(calibration);
  } catch (const std::runtime_error& e) {
    throw UserError(e.what());
  }
}

}  // namespace lidar_completion::tools

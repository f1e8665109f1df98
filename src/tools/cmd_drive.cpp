// lidar_completion simulate-drive: a KITTI-like rosbag of a simulated drive.
#include <iostream>

#include "commands.h"
#include "json_output.h"
#include "library_options.h"
#include "lidar_completion/ros/drive_bag.h"
#include "progress.h"

namespace lidar_completion::tools {

Command addSimulateDriveCommand(CLI::App& app) {
  struct Options : LibraryOptions {
    std::string out, kitti_raw;
    DriveConfig drive;
    std::string calibration =
        std::string(LC_PACKAGE_DIR) + "/config/sensors/hdl64e_s2.1_calibration.json";
  };
  auto opt = std::make_shared<Options>();
  opt->splits = {"test"};
  CLI::App* cmd = app.add_subcommand("simulate-drive",
                                     "Simulate a drive past parked and moving cars into a "
                                     "rosbag in kitti2bag's layout, with ground-truth tracks");
  addLibraryOptions(cmd, *opt);
  cmd->add_option("--out", opt->out, "Output bag");
  cmd->add_option("--kitti-raw", opt->kitti_raw,
                  "Also (or only) write the drive in KITTI's raw layout under this date folder");
  cmd->add_option("--frames", opt->drive.frames, "Sweeps at 10 Hz (default 50)");
  cmd->add_option("--seed", opt->drive.seed, "Seed (default 1)");
  cmd->add_option("--speed", opt->drive.ego_speed, "Ego speed, m/s (default 8)");
  cmd->add_option("--oncoming", opt->drive.oncoming_cars, "Oncoming cars (default 4)");
  cmd->add_flag(
      "--clutter", opt->drive.clutter,
      "Add pedestrians, hedges, garden walls and buildings beside the street (untracked)");
  cmd->add_option("--threads", opt->drive.lidar.num_threads, "Ray-casting threads (default 1)");
  cmd->add_option("--calibration", opt->calibration,
                  "LiDAR calibration JSON (default: HDL-64E S2.1)");
  return [opt]() {
    const std::vector<LaserCalibration> lasers =
        validateAndLoadLasers(opt->drive, opt->calibration);
    const MeshLibrary library = loadLibrary(*opt);
    const std::vector<const LibraryMesh*> meshes = library.all();
    if (opt->out.empty() && opt->kitti_raw.empty())
      throw UserError("give --out X.bag and/or --kitti-raw DIR");
    const DriveSimulator drive(meshes, lasers, opt->drive);
    std::string raw_dir;
    if (!opt->kitti_raw.empty())
      raw_dir = writeKittiRawDrive(drive, opt->kitti_raw);
    DriveBagSummary s;
    if (!opt->out.empty()) {
      ProgressBar bar("simulate-drive");
      s = writeDriveBag(drive, opt->out,
                        [&](std::size_t done, std::size_t total) { bar.update(done, total); });
    }
    printJson({{"out", opt->out},
               {"kitti_raw", raw_dir},
               {"frames", s.frames},
               {"points_per_sweep", s.frames ? s.points / s.frames : 0},
               {"tracked_objects", s.tracked_objects},
               {"meshes", meshes.size()},
               {"seconds", s.seconds}});
    return kOk;
  };
}

}  // namespace lidar_completion::tools

// lidar_completion kitti2bag / kitti-cars: real KITTI raw drives to a bag, and to PCN's car layout.
#include <algorithm>
#include <cstdio>

#include "commands.h"
#include "json_output.h"
#include "lidar_completion/ros/drive_bag.h"
#include "progress.h"

namespace lidar_completion::tools {
namespace {

KittiDrive openDrive(const std::string& dir, bool read_oxts) {
  try {
    return KittiDrive::open(dir, read_oxts);
  } catch (const KittiFormatError& e) {
    const std::string what = e.what();
    if (read_oxts && what.find("oxts") != std::string::npos)
      throw UserError(what + " (--no-oxts converts the drive without world -> base_link)");
    throw UserError(what);
  }
}

/// The OXTS fixes' position accuracy over the drive ({median, max}, metres; null without OXTS),
/// and a warning when a typical fix is too coarse for parked cars' memories (session 35: white
/// jitter of 10 cm makes track accumulation worse than each sweep alone; 2 cm costs 0.4-0.7
/// CD-L1).
nlohmann::json oxtsAccuracy(const KittiDrive& drive) {
  if (drive.oxts.empty())
    return nullptr;
  std::vector<double> accuracy;
  for (const OxtsPacket& p : drive.oxts)
    accuracy.push_back(positionAccuracy(p));
  std::sort(accuracy.begin(), accuracy.end());
  const double median = accuracy[accuracy.size() / 2];
  constexpr double kCoarse = 0.05;  // metres
  if (median > kCoarse) {
    std::fprintf(stderr,
                 "kitti2bag: warning: the OXTS fixes' median position accuracy is %.3f m (above "
                 "%.2f m: no RTK fix?); world -> base_link may jitter enough to blur parked cars "
                 "remembered in it: replay with track_accumulation_max_points:=256 or "
                 "fixed_frame:='' (docs/RESULTS.md, session 35)\n",
                 median, kCoarse);
  }
  return {{"median", median}, {"max", accuracy.back()}};
}

}  // namespace

Command addKitti2BagCommand(CLI::App& app) {
  struct Options {
    std::string drive, out;
    bool no_oxts = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("kitti2bag",
                         "A KITTI raw drive (velodyne, timestamps, tracklets, calibration) "
                         "to a rosbag with tracks and segmented objects");
  cmd->add_option("--drive", opt->drive, "The <date>_drive_<n>_sync folder")->required();
  cmd->add_option("--out", opt->out, "Output bag")->required();
  cmd->add_flag("--no-oxts", opt->no_oxts,
                "Do not read oxts/: the bag gets no /tf world -> base_link (a fixed frame for "
                "tracking and accumulation)");
  return [opt]() {
    const KittiDrive drive = openDrive(opt->drive, !opt->no_oxts);
    ProgressBar bar("kitti2bag");
    DriveBagSummary s;
    try {
      s = writeKittiBag(drive, opt->out, [&](std::size_t d, std::size_t t) { bar.update(d, t); });
    } catch (const KittiFormatError& e) {
      throw UserError(e.what());
    }
    printJson(
        {{"out", opt->out},
         {"frames", s.frames},
         {"tracklets", drive.tracklets.size()},
         {"imu_to_velo",
          drive.has_imu_to_velo ? "calib_imu_to_velo.txt" : "identity (no calibration file)"},
         {"world_to_base_link",
          drive.imu_poses.empty() ? (opt->no_oxts ? "none (--no-oxts)" : "none (no oxts/data)")
                                  : "oxts (" + std::to_string(drive.imu_poses.size()) + " poses)"},
         {"oxts_position_accuracy_m", oxtsAccuracy(drive)},
         {"seconds", s.seconds}});
    return kOk;
  };
}

Command addKittiCarsCommand(CLI::App& app) {
  struct Options {
    std::string drive, out;
    BoxCrop crop;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("kitti-cars",
                                     "Export PCN's KITTI car layout (cars/, bboxes/, tracklets/) "
                                     "from a raw drive");
  cmd->add_option("--drive", opt->drive, "The <date>_drive_<n>_sync folder")->required();
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->add_option("--ground-clearance", opt->crop.ground_clearance,
                  "Drop points lower than this many metres above each box's bottom face, where "
                  "the road's returns are (default 0: every point in the box, PCN's protocol)");
  return [opt]() {
    try {
      opt->crop.validate();
    } catch (const std::invalid_argument& e) {
      throw UserError(std::string("--ground-clearance: ") + e.what());
    }
    const KittiDrive drive = openDrive(opt->drive, false);  // the cars need no poses
    if (drive.tracklets.empty())
      throw UserError(opt->drive + ": no tracklet_labels.xml, no cars to export");
    KittiCarExport s;
    try {
      s = exportKittiCars(drive, opt->out, opt->crop);
    } catch (const KittiFormatError& e) {
      throw UserError(e.what());
    }
    printJson({{"out", opt->out},
               {"cars", s.cars},
               {"tracklets", s.tracklets},
               {"frames_with_cars", s.frames},
               {"ground_clearance", opt->crop.ground_clearance}});
    return kOk;
  };
}

}  // namespace lidar_completion::tools

#pragma once
/// Subcommands of the `lidar_completion` tool. Each registers its options on the app and
/// returns the callback that runs it; callbacks return the process exit code.

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>

#include "lidar_completion/core/surface_projection.h"

namespace lidar_completion::tools {

/// Exit codes shared by every subcommand.
enum ExitCode : int {
  kOk = 0,
  kFailure = 1,     ///< a computation or an external program failed
  kInputError = 2,  ///< a missing, unreadable or malformed input, or a bad option value
};

/// An error in what the user gave (file or value); reported with exit code 2.
class UserError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Command = std::function<int()>;

/// --surface-projection and --surface-mirror (`complete`, `eval`): core/surface_projection.h.
inline void addSurfaceProjectionOptions(CLI::App* cmd, SurfaceProjectionConfig& config) {
  cmd->add_option("--surface-projection", config.radius,
                  "Radius (canonical frame, car length 1) within which the network's points are "
                  "projected onto the measured surface (default 0.05; 0: the network's own points)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--surface-mirror", config.mirror,
                  "Project onto the scan mirrored in the car's plane of symmetry too (default "
                  "true)");
  cmd->add_option("--surface-max-points", config.max_measured_points,
                  "Measured points the projection uses at most: larger scans are thinned "
                  "uniformly, fixed seed (default 4096; 0: all)");
}

Command addLossCommand(CLI::App& app);
Command addMetricsCommand(CLI::App& app);
Command addDistillCommand(CLI::App& app);
Command addNormalizeCommand(CLI::App& app);
Command addMeshesCommand(CLI::App& app);
Command addDatasetCommand(CLI::App& app);
Command addSimulateDriveCommand(CLI::App& app);
Command addKitti2BagCommand(CLI::App& app);
Command addKittiCarsCommand(CLI::App& app);
Command addTrainCommand(CLI::App& app);
Command addEvalCommand(CLI::App& app);
Command addCompleteCommand(CLI::App& app);
Command addSegmentEvalCommand(CLI::App& app);
Command addTrackEvalCommand(CLI::App& app);

}  // namespace lidar_completion::tools

#include <iostream>
#include <map>
#include <stdexcept>

#include "commands.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/model/manifest.h"
#include "lidar_completion/sim/kitti.h"

using namespace lidar_completion;

int main(int argc, char** argv) {
  CLI::App app{
      "lidar_completion: Chamfer losses, metrics and loss distillation for LiDAR object "
      "completion"};
  app.require_subcommand(1);
  std::map<std::string, tools::Command> commands;
  commands["loss"] = tools::addLossCommand(app);
  commands["metrics"] = tools::addMetricsCommand(app);
  commands["distill"] = tools::addDistillCommand(app);
  commands["normalize"] = tools::addNormalizeCommand(app);
  commands["meshes"] = tools::addMeshesCommand(app);
  commands["dataset"] = tools::addDatasetCommand(app);
  commands["simulate-drive"] = tools::addSimulateDriveCommand(app);
  commands["kitti2bag"] = tools::addKitti2BagCommand(app);
  commands["kitti-cars"] = tools::addKittiCarsCommand(app);
  commands["train"] = tools::addTrainCommand(app);
  commands["eval"] = tools::addEvalCommand(app);
  commands["complete"] = tools::addCompleteCommand(app);
  commands["segment-eval"] = tools::addSegmentEvalCommand(app);
  commands["track-eval"] = tools::addTrackEvalCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return tools::kInputError;
  }
  const std::string name = app.get_subcommands().front()->get_name();
  // Errors in what the user gave exit 2 with "error:"; anything else exits 1 with "failed:".
  auto report = [&](const char* kind, const std::exception& e, int code) {
    std::cerr << "lidar_completion " << name << ": " << kind << ": " << e.what() << "\n";
    return code;
  };
  try {
    return commands.at(name)();
  } catch (const PointCloudIoError& e) {
    return report("error", e, tools::kInputError);
  } catch (const std::invalid_argument& e) {  // a bad value: InvalidInput, InvalidLossSpec, ...
    return report("error", e, tools::kInputError);
  } catch (const ModelError& e) {
    return report("error", e, tools::kInputError);
  } catch (const KittiFormatError& e) {
    return report("error", e, tools::kInputError);
  } catch (const tools::UserError& e) {
    return report("error", e, tools::kInputError);
  } catch (const std::exception& e) {
    return report("failed", e, tools::kFailure);
  }
}

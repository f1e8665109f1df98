#include <iostream>
#include <map>

#include "commands.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/core/point_cloud.h"
#include "lidar_completion/losses/registry.h"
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
  try {
    return commands.at(name)();
  } catch (const PointCloudIoError& e) {
    std::cerr << "lidar_completion " << name << ": error: " << e.what() << "\n";
    return tools::kInputError;
  } catch (const InvalidLossSpec& e) {
    std::cerr << "lidar_completion " << name << ": error: " << e.what() << "\n";
    return tools::kInputError;
  } catch (const InvalidInput& e) {
    std::cerr << "lidar_completion " << name << ": error: " << e.what() << "\n";
    return tools::kInputError;
  } catch (const ModelError& e) {
    std::cerr << "lidar_completion " << name << ": error: " << e.what() << "\n";
    return tools::kInputError;
  } catch (const KittiFormatError& e) {
    std::cerr << "lidar_completion " << name << ": error: " << e.what() << "\n";
    return tools::kInputError;
  } catch (const tools::UserError& e) {
    std::cerr << "lidar_completion " << name << ": error: " << e.what() << "\n";
    return tools::kInputError;
  } catch (const std::exception& e) {
    std::cerr << "lidar_completion " << name << ": failed: " << e.what() << "\n";
    return tools::kFailure;
  }
}

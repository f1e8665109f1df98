// lidar_completion eval: the paper's metrics for a model on unseen meshes, KITTI-layout cars and
// real scans.
#include <iostream>

#include "commands.h"
#include "json_output.h"
#include "lidar_completion/model/manifest.h"
#include "lidar_completion/train/evaluator.h"

namespace lidar_completion::tools {

Command addEvalCommand(CLI::App& app) {
  auto opt = std::make_shared<EvalConfig>();
  CLI::App* cmd =
      app.add_subcommand("eval",
                         "Evaluate a model: CD-L1/CD-L2 x1e3 and F1@1% on a data set split, "
                         "Fidelity/MMD x1e3 and Consistency on KITTI-layout cars");
  cmd->add_option("--model", opt->model_path, "Model file (.pt or .ts, manifest beside it)")
      ->required();
  cmd->add_option("--data", opt->dataset, "Data set folder (lidar_completion dataset)");
  cmd->add_option("--split", opt->split, "Split to evaluate (default test: unseen meshes)");
  cmd->add_option("--complete-surface", opt->complete_surface,
                  "Ground truth of the split: mesh (every triangle, default) or visible (the "
                  "surface a sensor outside the car could see)")
      ->check(CLI::IsMember({"mesh", "visible"}));
  cmd->add_option("--kitti", opt->kitti_sets,
                  "PCN KITTI layout folder (kitti-cars output; repeatable)");
  cmd->add_option("--real", opt->real_scans,
                  "A real partial scan in the canonical frame (repeatable)");
  cmd->add_option("--bank", opt->bank, "MMD reference bank folder (default <data>/train/complete)");
  cmd->add_option("--out", opt->out_dir, "Write results.json, results.md and grid.png here");
  cmd->add_option("--limit", opt->limit, "At most this many samples per set");
  cmd->add_option("--threads", opt->num_threads, "Threads (default 2)");
  addSurfaceProjectionOptions(cmd, opt->surface_projection);
  return [opt]() {
    if (opt->dataset.empty() && opt->kitti_sets.empty() && opt->real_scans.empty()) {
      throw UserError("nothing to evaluate: give --data, --kitti or --real");
    }
    EvalResult r;
    try {
      r = evaluate(*opt);
    } catch (const ModelError& e) {
      throw UserError(e.what());
    }
    std::cerr << r.markdown;
    nlohmann::json j;
    for (const auto& [name, m] : r.sets) {
      j[name]["samples"] = m.samples;
      j[name]["mean"] = m.mean;
    }
    printJson({{"model", opt->model_path}, {"sets", j}, {"seconds", r.seconds}});
    return kOk;
  };
}

}  // namespace lidar_completion::tools

// lidar_completion metrics: CD-L1, CD-L2, F-score, and Fidelity / MMD when given.
#include "commands.h"
#include "json_output.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/core/metrics.h"

namespace lidar_completion::tools {

Command addMetricsCommand(CLI::App& app) {
  struct Options {
    std::string pred, gt, input, bank;
    double tau = 0.01;
    int threads = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("metrics",
                                     "Completion metrics of a prediction; prints JSON "
                                     "(raw values, not x1e3)");
  cmd->add_option("--pred", opt->pred, "Completed / predicted cloud (.pcd or .ply)")->required();
  cmd->add_option("--gt", opt->gt, "Ground-truth cloud (.pcd or .ply)")->required();
  cmd->add_option("--input", opt->input, "Partial input cloud: adds Fidelity (input -> pred)");
  cmd->add_option("--bank", opt->bank, "Directory of reference clouds: adds MMD");
  cmd->add_option("--tau", opt->tau, "F-score distance threshold (default 0.01)");
  cmd->add_option("--threads", opt->threads, "Nearest-neighbour threads (0 = all cores)");
  return [opt]() {
    if (!(opt->tau > 0))
      throw UserError("--tau must be > 0");
    NearestNeighborConfig nn;
    nn.num_threads = opt->threads;
    nn.validate();
    const PointCloud pred = loadPointCloud(opt->pred);
    const PointCloud gt = loadPointCloud(opt->gt);
    const ChamferMetrics m = chamferMetrics(pred, gt, opt->tau, nn);
    nlohmann::json out{{"cd_l1", m.cd_l1},
                       {"cd_l1_to_truth", m.cd_l1_to_truth},
                       {"cd_l1_to_output", m.cd_l1_to_output},
                       {"cd_l2", m.cd_l2},
                       {"f_score", m.f_score},
                       {"precision", m.precision},
                       {"recall", m.recall},
                       {"tau", opt->tau},
                       {"pred_points", pred.size()},
                       {"gt_points", gt.size()}};
    if (!opt->input.empty()) {
      const PointCloud input = loadPointCloud(opt->input);
      out["fidelity"] = fidelity(input, pred, nn);
      out["input_points"] = input.size();
    }
    if (!opt->bank.empty()) {
      ReferenceBankConfig bank_config;
      bank_config.num_threads = bank_config.search_threads = nn.resolvedThreads();
      const ReferenceBank bank = ReferenceBank::loadDirectory(opt->bank, bank_config);
      const ReferenceBank::Match match = bank.closest(pred);
      out["mmd"] = match.cd_l2;
      out["mmd_closest"] = bank.name(match.index);
      out["bank_size"] = bank.size();
    }
    printJson(out);
    return kOk;
  };
}

Command addNormalizeCommand(CLI::App& app) {
  struct Options {
    std::string in, out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "normalize", "Centre a cloud on its bounding box and scale its longest side to 1");
  cmd->add_option("--in", opt->in, "Input cloud (.pcd or .ply)")->required();
  cmd->add_option("--out", opt->out, "Output cloud (.pcd or .ply)")->required();
  return [opt]() {
    const PointCloud cloud = loadPointCloud(opt->in);
    requireFiniteNonEmpty(view(cloud), opt->in);
    savePointCloud(opt->out, normalizeToUnitBox(cloud));
    printJson({{"in", opt->in}, {"out", opt->out}, {"points", cloud.size()}});
    return kOk;
  };
}

}  // namespace lidar_completion::tools

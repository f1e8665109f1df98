// lidar_completion loss: one loss of the registry between two clouds, and optionally its gradient.
#include <fstream>
#include <iomanip>

#include "commands.h"
#include "json_output.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/losses/registry.h"
#include "lidar_completion/tensor/cloud_tensor.h"

namespace lidar_completion::tools {

Command addLossCommand(CLI::App& app) {
  struct Options {
    std::string pred, gt, loss, reduction = "mean", grad_out;
    std::vector<std::string> params;
    int threads = 1;
  };
  auto opt = std::make_shared<Options>();
  std::string names;
  for (const auto& n : lossNames())
    names += (names.empty() ? "" : " ") + n;
  CLI::App* cmd = app.add_subcommand("loss",
                                     "Compute one loss between a prediction and a ground "
                                     "truth; prints one JSON object");
  cmd->add_option("--pred", opt->pred, "Predicted cloud (.pcd or .ply)")->required();
  cmd->add_option("--gt", opt->gt, "Ground-truth cloud (.pcd or .ply)")->required();
  cmd->add_option("--loss", opt->loss, "Loss name: " + names)->required();
  cmd->add_option("--param", opt->params, "Loss parameter key=value (repeatable)");
  cmd->add_option("--reduction", opt->reduction, "mean | sum (see docs/LOSSES.md)");
  cmd->add_option("--grad-out", opt->grad_out,
                  "Write dValue/dpred, one 'gx gy gz' line per predicted point");
  cmd->add_option("--threads", opt->threads, "Nearest-neighbour threads (0 = all cores)");
  return [opt]() {
    const LossSpec spec = parseLossSpec(opt->loss, opt->params, opt->reduction);
    const auto loss = makeLoss(spec);
    const PointCloud pred = loadPointCloud(opt->pred);
    const PointCloud gt = loadPointCloud(opt->gt);
    requireFiniteNonEmpty(view(pred), opt->pred);
    requireFiniteNonEmpty(view(gt), opt->gt);
    at::Tensor pred_t = cloudToTensor(pred).requires_grad_(!opt->grad_out.empty());
    const at::Tensor gt_t = cloudToTensor(gt);
    ChamferOptions options;
    options.nearest_neighbor.num_threads = opt->threads;
    at::Tensor value = (*loss)(pred_t, gt_t, options);
    if (!opt->grad_out.empty()) {
      value.backward();
      const PointCloud grad = tensorToCloud(pred_t.grad());
      std::ofstream out(opt->grad_out);
      if (!out)
        throw UserError(opt->grad_out + ": cannot open for writing");
      out << std::setprecision(17);
      for (const auto& g : grad)
        out << g.x() << ' ' << g.y() << ' ' << g.z() << '\n';
      if (!out)
        throw UserError(opt->grad_out + ": write failed");
    }
    printJson({{"loss", loss->name()},
               {"params", parametersToJson(loss->parameters())},
               {"reduction", reductionName(loss->reduction())},
               {"value", value.item<double>()},
               {"pred_points", pred.size()},
               {"gt_points", gt.size()}});
    return kOk;
  };
}

}  // namespace lidar_completion::tools

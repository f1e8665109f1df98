// lidar_completion train: the paper's Alg. 2 with any loss of the registry.
#include <chrono>
#include <cstdio>

#include "commands.h"
#include "json_output.h"
#include "lidar_completion/train/trainer.h"

namespace lidar_completion::tools {

Command addTrainCommand(CLI::App& app) {
  struct Options {
    std::string config;
    bool resume = false;
    long long steps = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("train", "Train a completion network (config/train/*.yaml)");
  cmd->add_option("--config", opt->config, "Training config YAML")->required();
  cmd->add_flag("--resume", opt->resume, "Continue from out_dir/checkpoint.pt");
  cmd->add_option("--steps", opt->steps, "Override the config's steps");
  return [opt]() {
    TrainConfig config;
    try {
      config = TrainConfig::fromYaml(opt->config);
      if (opt->steps > 0)
        config.steps = opt->steps;
      config.validate();
    } catch (const std::invalid_argument& e) {
      throw UserError(e.what());
    }
    const auto start = std::chrono::steady_clock::now();
    const TrainResult r = train(config, opt->resume, [&](const TrainProgress& p) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = p.seconds_per_step * static_cast<double>(p.steps - p.step);
      std::fprintf(stderr,
                   "\rtrain %lld/%lld  loss %.5g  %.3f s/step  val CD-L1 x1e3 %s  elapsed %.0f s  "
                   "ETA %.0f s   ",
                   p.step, p.steps, p.loss, p.seconds_per_step,
                   p.val_cd_l1 >= 0 ? std::to_string(1e3 * p.val_cd_l1).c_str() : "-", elapsed,
                   eta);
      if (p.step == p.steps)
        std::fprintf(stderr, "\n");
    });
    printJson({{"model", r.model_path},
               {"steps", r.steps},
               {"final_loss", r.final_loss},
               {"best_val_cd_l1_x1e3", r.best_val_cd_l1 >= 0 ? 1e3 * r.best_val_cd_l1 : -1.0},
               {"seconds", r.seconds},
               {"seconds_per_step", r.seconds_per_step}});
    return kOk;
  };
}

}  // namespace lidar_completion::tools

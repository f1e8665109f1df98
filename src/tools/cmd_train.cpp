// lidar_completion train: the paper's Alg. 2 with any loss of the registry.
#include <chrono>
#include <cstdio>

#include "commands.h"
#include "json_output.h"
#include "lidar_completion/core/sha256.h"
#include "lidar_completion/train/trainer.h"

namespace lidar_completion::tools {

Command addTrainCommand(CLI::App& app) {
  struct Options {
    std::string config;
    bool resume = false;
    long long steps = 0, stop_after = 0;
    // Distributed: unset (-1 / empty) means torchrun's environment variable, then the default.
    int world_size = -1, rank = -1, master_port = -1;
    std::string master_addr;
    double timeout_s = 0;
    bool per_parameter = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("train", "Train a completion network (config/train/*.yaml)");
  cmd->add_option("--config", opt->config, "Training config YAML")->required();
  cmd->add_flag("--resume", opt->resume, "Continue from out_dir/checkpoint.pt");
  cmd->add_option("--steps", opt->steps, "Override the config's steps");
  cmd->add_option("--stop-after", opt->stop_after,
                  "Stop with a checkpoint after this step (resume later with --resume)");
  cmd->add_option("--world-size", opt->world_size,
                  "Data-parallel ranks (default $WORLD_SIZE, else 1); batch_size is the global "
                  "batch");
  cmd->add_option("--rank", opt->rank, "This process's rank (default $RANK, else 0)");
  cmd->add_option("--master-addr", opt->master_addr,
                  "Host of rank 0's rendezvous store (default $MASTER_ADDR, else 127.0.0.1)");
  cmd->add_option("--master-port", opt->master_port,
                  "Port of the store (default $MASTER_PORT, else 29500)");
  cmd->add_option("--dist-timeout", opt->timeout_s,
                  "Seconds to wait for the other ranks at rendezvous and in every all-reduce "
                  "(default 120)");
  cmd->add_flag("--allreduce-per-parameter", opt->per_parameter,
                "One all-reduce per parameter instead of one flattened bucket (benchmark)");
  return [opt]() {
    TrainConfig config;
    try {
      config = TrainConfig::fromYaml(opt->config);
      if (opt->steps > 0)
        config.steps = opt->steps;
      config.stop_after = opt->stop_after;
      config.validate();
    } catch (const std::invalid_argument& e) {
      throw UserError(e.what());
    }
    DistributedConfig dist;
    try {
      dist = DistributedConfig::fromEnvironment();  // flags win over the environment
      if (opt->world_size >= 0)
        dist.world_size = opt->world_size;
      if (opt->rank >= 0)
        dist.rank = opt->rank;
      if (!opt->master_addr.empty())
        dist.master_addr = opt->master_addr;
      if (opt->master_port >= 0)
        dist.master_port = opt->master_port;
      if (opt->timeout_s > 0)
        dist.timeout_s = opt->timeout_s;
      dist.flat_bucket = !opt->per_parameter;
      dist.validate();
    } catch (const std::invalid_argument& e) {
      throw UserError(e.what());
    }
    // Ranks must agree on everything that shapes the run: the config file and the overrides.
    dist.config_digest =
        sha256Hex(sha256OfFile(opt->config) + " steps=" + std::to_string(config.steps) +
                  " world=" + std::to_string(dist.world_size));
    const bool quiet = dist.rank != 0;  // one progress line per run: rank 0's
    const auto start = std::chrono::steady_clock::now();
    const TrainResult r = train(
        config, opt->resume,
        [&](const TrainProgress& p) {
          if (quiet)
            return;
          const double elapsed =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          const double eta = p.seconds_per_step * static_cast<double>(p.steps - p.step);
          std::fprintf(
              stderr,
              "\rtrain %lld/%lld  loss %.5g  %.3f s/step  val CD-L1 x1e3 %s  elapsed %.0f s  "
              "ETA %.0f s   ",
              p.step, p.steps, p.loss, p.seconds_per_step,
              p.val_cd_l1 >= 0 ? std::to_string(1e3 * p.val_cd_l1).c_str() : "-", elapsed, eta);
          if (p.step == p.steps)
            std::fprintf(stderr, "\n");
        },
        dist);
    printJson({{"model", r.model_path},
               {"rank", dist.rank},
               {"world_size", dist.world_size},
               {"steps", r.steps},
               {"final_loss", r.final_loss},
               {"best_val_cd_l1_x1e3", r.best_val_cd_l1 >= 0 ? 1e3 * r.best_val_cd_l1 : -1.0},
               {"seconds", r.seconds},
               {"seconds_per_step", r.seconds_per_step}});
    return kOk;
  };
}

}  // namespace lidar_completion::tools

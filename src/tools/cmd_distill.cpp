// lidar_completion distill: loss distillation by gradient matching (paper Alg. 1).
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "lidar_completion/core/gnuplot.h"
#include "lidar_completion/losses/distillation.h"
#include "lidar_completion/losses/registry.h"

namespace lidar_completion::tools {
namespace {

std::string paramsText(const WeightingFunction& w) {
  std::ostringstream out;
  for (const auto& key : w.parameterNames())
    out << key << "=" << w.parameter(key) << " ";
  std::string s = out.str();
  return s.empty() ? "-" : s.substr(0, s.size() - 1);
}

void writeYaml(const std::string& path, const std::vector<DistillationResult>& results,
               const DistanceDistribution& dist, const DistillationConfig& config) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Comment("Written by `lidar_completion distill` (loss distillation, paper Alg. 1)");
  y << YAML::Key << "reference" << YAML::Value << YAML::BeginMap << YAML::Key << "name"
    << YAML::Value << "hyper_cd" << YAML::Key << "params" << YAML::Value << YAML::BeginMap
    << YAML::Key << "alpha" << YAML::Value << config.hyper_alpha << YAML::EndMap << YAML::EndMap;
  y << YAML::Key << "grid" << YAML::Value << YAML::BeginMap << YAML::Key << "d_min" << YAML::Value
    << dist.d.front() << YAML::Key << "d_max" << YAML::Value << dist.d.back() << YAML::Key
    << "points" << YAML::Value << dist.d.size() << YAML::Key << "distribution" << YAML::Value
    << dist.source << YAML::EndMap;
  y << YAML::Key << "method" << YAML::Value << methodName(config.method);
  auto lossMap = [&](const DistillationResult& r) {
    y << YAML::BeginMap << YAML::Key << "name" << YAML::Value << densityName(r.best.density);
    y << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
    for (const auto& key : r.best.parameterNames()) {
      y << YAML::Key << key << YAML::Value << r.best.parameter(key);
    }
    y << YAML::Key << "offset" << YAML::Value << "mode" << YAML::EndMap << YAML::EndMap;
  };
  y << YAML::Key << "loss" << YAML::Value;
  lossMap(results.front());
  y << YAML::Key << "ranking" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < results.size(); ++i) {
    y << YAML::BeginMap << YAML::Key << "rank" << YAML::Value << i + 1;
    y << YAML::Key << "objective" << YAML::Value << results[i].objective;
    y << YAML::Key << "candidates" << YAML::Value << results[i].candidates;
    y << YAML::Key << "loss" << YAML::Value;
    lossMap(results[i]);
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  std::ofstream out(path);
  if (!out)
    throw UserError(path + ": cannot open for writing");
  out << y.c_str() << "\n";
}

void writePlot(const std::string& png, const std::vector<DistillationResult>& results,
               const DistanceDistribution& dist, const std::vector<double>& reference,
               const DistillationConfig& config) {
  if (!gnuplotAvailable())
    throw std::runtime_error("--plot needs gnuplot (Debian package gnuplot-nox); not found");
  const std::string data = png + ".dat", script = png + ".gp";
  {
    std::ofstream out(data);
    if (!out)
      throw UserError(data + ": cannot open for writing");
    out << std::setprecision(10) << "# d p z_H";
    for (const auto& r : results)
      out << ' ' << densityName(r.best.density);
    out << '\n';
    for (std::size_t i = 0; i < dist.d.size(); ++i) {
      out << dist.d[i] << ' ' << dist.p[i] << ' ' << reference[i];
      for (const auto& r : results)
        out << ' ' << r.z_w[i];
      out << '\n';
    }
  }
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,650 enhanced font 'sans,11'\n"
     << "set output '" << png << "'\n"
     << "set title 'Gradient matching (" << methodName(config.method) << "): rescaled z_W vs "
     << "HyperCD z_H (alpha=" << config.hyper_alpha << ")'\n"
     << "set xlabel 'nearest-neighbour distance d'\nset ylabel 'gradient weight / max'\n"
     << "set key outside right\nset grid\n"
     << "plot '" << data << "' using 1:3 with lines lw 4 lc rgb 'black' title 'HyperCD z_H'";
  for (std::size_t i = 0; i < results.size(); ++i) {
    gp << ", '' using 1:" << i + 4 << " with lines lw 2 title '" << i + 1 << ". "
       << densityName(results[i].best.density) << " " << paramsText(results[i].best)
       << "' noenhanced";
  }
  gp << "\n";
  std::string error;
  if (!runGnuplot(script, gp.str(), /*quiet=*/false, &error))
    throw std::runtime_error(error);
}

}  // namespace

Command addDistillCommand(CLI::App& app) {
  struct Options {
    std::string histogram, out, plot, method = "exact";
    double alpha = 1.0, delta = 1e-4, grid_max = 0.01, grid_step = 2e-4;
    std::vector<std::string> densities;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "distill",
      "Loss distillation by gradient matching: rank the weighting densities against "
      "HyperCD");
  cmd->add_option("--histogram", opt->histogram,
                  "Reference distance distribution, CSV 'd,p' (default: uniform on the grid)");
  cmd->add_option("--alpha", opt->alpha, "HyperCD alpha of the reference curve (default 1)");
  cmd->add_option("--method", opt->method, "exact | density_only | forward_difference");
  cmd->add_option("--delta", opt->delta, "Forward-difference step (default 1e-4)");
  cmd->add_option("--grid-max", opt->grid_max, "Largest distance of the grid (default 0.01)");
  cmd->add_option("--grid-step", opt->grid_step, "Grid step (default 2e-4)");
  cmd->add_option("--density", opt->densities, "Only these densities (repeatable)");
  cmd->add_option("--out", opt->out, "Write the ranking and best loss as YAML");
  cmd->add_option("--plot", opt->plot, "Write a PNG of the rescaled curves (needs gnuplot)");
  return [opt]() {
    DistillationConfig config;
    try {
      config.hyper_alpha = opt->alpha;
      config.delta = opt->delta;
      config.method = methodFromName(opt->method);
      for (const auto& name : opt->densities)
        config.densities.push_back(densityFromName(name));
      config.validate();
    } catch (const std::invalid_argument& e) {
      throw UserError(e.what());
    }
    DistanceDistribution dist;
    try {
      dist = opt->histogram.empty()
                 ? DistanceDistribution::uniformGrid(0.0, opt->grid_max, opt->grid_step)
                 : DistanceDistribution::fromHistogram(opt->histogram, 0.0, opt->grid_max,
                                                       opt->grid_step);
    } catch (const std::exception& e) {
      throw UserError(e.what());
    }
    const auto results = distill(dist, config);
    std::cout << "Loss distillation (" << methodName(config.method)
              << ", HyperCD alpha=" << config.hyper_alpha << ", " << dist.d.size()
              << " distances in [0, " << dist.d.back() << "], p(d): " << dist.source << ")\n";
    std::cout << std::left << std::setw(6) << "rank" << std::setw(16) << "density" << std::setw(24)
              << "best parameters" << std::setw(14) << "objective"
              << "candidates\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      std::cout << std::left << std::setw(6) << i + 1 << std::setw(16)
                << densityName(results[i].best.density) << std::setw(24)
                << paramsText(results[i].best) << std::setw(14) << std::setprecision(6)
                << results[i].objective << results[i].candidates << "\n";
    }
    if (!opt->out.empty()) {
      writeYaml(opt->out, results, dist, config);
      std::cout << "wrote " << opt->out << "\n";
    }
    if (!opt->plot.empty()) {
      writePlot(opt->plot, results, dist, rescaledReference(dist, config.hyper_alpha), config);
      std::cout << "wrote " << opt->plot << "\n";
    }
    return kOk;
  };
}

}  // namespace lidar_completion::tools

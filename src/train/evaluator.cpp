#include "lidar_completion/train/evaluator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lidar_completion/core/io.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/model/completer.h"
#include "lidar_completion/sim/dataset.h"
#include "lidar_completion/sim/kitti.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

struct Accumulator {
  std::map<std::string, std::vector<double>> values;
  void add(const std::string& k, double v) { values[k].push_back(v); }
  SetMetrics finish() const {
    SetMetrics m;
    for (const auto& [k, v] : values) {
      double sum = 0, sq = 0;
      for (double x : v) sum += x;
      const double mean = sum / static_cast<double>(v.size());
      for (double x : v) sq += (x - mean) * (x - mean);
      m.mean[k] = mean;
      m.stddev[k] = v.size() > 1 ? std::sqrt(sq / static_cast<double>(v.size() - 1)) : 0.0;
      m.samples = std::max(m.samples, v.size());
    }
    return m;
  }
};

void writeGrid(const fs::path& dir, const std::vector<std::array<PointCloud, 3>>& examples) {
  if (examples.empty() || std::system("command -v gnuplot >/dev/null 2>&1") != 0) return;
  std::ofstream gp(dir / "grid.gp");
  gp << "set terminal pngcairo size 1200," << 300 * examples.size() << "\nset output '" << (dir / "grid.png").string()
     << "'\nset multiplot layout " << examples.size() << ",3\nset size ratio -1\nunset key\nset xrange [-0.6:0.6]\nset yrange [-0.35:0.35]\n";
  const char* titles[3] = {"input", "completion", "ground truth"};
  for (std::size_t e = 0; e < examples.size(); ++e) {
    for (int k = 0; k < 3; ++k) {
      const fs::path data = dir / ("grid_" + std::to_string(e) + "_" + std::to_string(k) + ".dat");
      std::ofstream out(data);
      for (const auto& p : examples[e][static_cast<std::size_t>(k)]) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      gp << "set title '" << titles[k] << " (side view)'\nplot '" << data.string() << "' using 1:2 with dots lc rgb '"
         << (k == 0 ? "red" : k == 1 ? "blue" : "black") << "'\n";
    }
  }
  gp << "unset multiplot\n";
  gp.close();
  std::system(("gnuplot '" + (dir / "grid.gp").string() + "' 2>/dev/null").c_str());
}

}  // namespace

double consistency(const std::vector<std::vector<PointCloud>>& tracks) {
  double sum = 0;
  std::size_t pairs = 0;
  for (const auto& track : tracks) {
    for (std::size_t i = 1; i < track.size(); ++i) {
      sum += chamferMetrics(track[i - 1], track[i]).cd_l1;
      ++pairs;
    }
  }
  return pairs ? sum / static_cast<double>(pairs) : 0.0;
}

EvalResult evaluate(const EvalConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  CompleterConfig cc;
  cc.model_path = config.model_path;
  cc.num_threads = config.num_threads;
  const auto completer = Completer::load(cc);
  NearestNeighborConfig nn;
  nn.num_threads = config.num_threads;
  EvalResult result;
  std::vector<std::array<PointCloud, 3>> examples;

  if (!config.dataset.empty()) {
    const DatasetReader reader = DatasetReader::open(config.dataset, config.split);
    if (reader.samples().empty()) throw std::runtime_error(config.dataset + ": no views in split " + config.split);
    Accumulator acc;
    const std::size_t n = config.limit > 0 ? std::min<std::size_t>(reader.samples().size(), static_cast<std::size_t>(config.limit))
                                           : reader.samples().size();
    for (std::size_t i = 0; i < n; ++i) {
      const PointCloud partial = reader.partial(i), gt = reader.complete(i);
      const PointCloud out = completer->complete(partial);
      const ChamferMetrics m = chamferMetrics(out, gt, config.tau, nn);
      acc.add("cd_l1_x1e3", 1e3 * m.cd_l1);
      acc.add("cd_l2_x1e3", 1e3 * m.cd_l2);
      acc.add("f1", m.f_score);
      acc.add("fidelity_x1e3", 1e3 * fidelity(partial, out, nn));
      if (examples.size() < 4 && i % std::max<std::size_t>(1, n / 4) == 0) examples.push_back({partial, out, gt});
    }
    result.sets[config.split] = acc.finish();
  }

  std::string bank_dir = config.bank;
  if (bank_dir.empty() && !config.dataset.empty()) bank_dir = (fs::path(config.dataset) / "train" / "complete").string();
  std::unique_ptr<ReferenceBank> bank;
  if (!bank_dir.empty() && (!config.kitti_sets.empty() || !config.real_scans.empty())) {
    ReferenceBankConfig bank_config;
    bank_config.num_threads = std::max(1, config.num_threads);
    bank_config.search_threads = bank_config.num_threads;
    bank = std::make_unique<ReferenceBank>(ReferenceBank::loadDirectory(bank_dir, bank_config));
  }
  for (const auto& dir : config.kitti_sets) {
    const KittiCarSet set = KittiCarSet::open(dir);
    Accumulator acc;
    std::map<std::string, PointCloud> completion_by_id;
    const std::size_t n = config.limit > 0 ? std::min<std::size_t>(set.cars.size(), static_cast<std::size_t>(config.limit)) : set.cars.size();
    for (std::size_t i = 0; i < n; ++i) {
      const CanonicalFrame frame = CanonicalFrame::fromCorners(set.cars[i].corners);
      const PointCloud partial = frame.toCanonical(set.cloud(i));
      const PointCloud out = completer->complete(partial);
      acc.add("fidelity_x1e3", 1e3 * fidelity(partial, out, nn));
      if (bank) acc.add("mmd_x1e3", 1e3 * bank->closest(out).cd_l2);
      acc.add("input_points", static_cast<double>(partial.size()));
      completion_by_id[set.cars[i].id] = out;
    }
    std::vector<std::vector<PointCloud>> tracks;
    for (const auto& ids : set.tracklets) {
      std::vector<PointCloud> track;
      for (const auto& id : ids) {
        if (completion_by_id.count(id)) track.push_back(completion_by_id[id]);
      }
      tracks.push_back(track);
    }
    SetMetrics m = acc.finish();
    m.mean["consistency_x1e3"] = 1e3 * consistency(tracks);
    result.sets["kitti:" + fs::path(dir).filename().string()] = m;
  }
  if (!config.real_scans.empty()) {
    Accumulator acc;
    for (const auto& path : config.real_scans) {
      const PointCloud partial = loadPointCloud(path);
      const PointCloud out = completer->complete(partial);
      acc.add("fidelity_x1e3", 1e3 * fidelity(partial, out, nn));
      if (bank) acc.add("mmd_x1e3", 1e3 * bank->closest(out).cd_l2);
    }
    result.sets["real"] = acc.finish();
  }

  std::ostringstream md;
  md << std::fixed << std::setprecision(3);
  md << "| set | samples | metric | mean | std |\n|---|---|---|---|---|\n";
  for (const auto& [name, m] : result.sets) {
    for (const auto& [k, v] : m.mean) md << "| " << name << " | " << m.samples << " | " << k << " | " << v << " | " << (m.stddev.count(k) ? m.stddev.at(k) : 0.0) << " |\n";
  }
  result.markdown = md.str();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!config.out_dir.empty()) {
    fs::create_directories(config.out_dir);
    nlohmann::json j;
    j["model"] = config.model_path;
    j["seconds"] = result.seconds;
    for (const auto& [name, m] : result.sets) {
      j["sets"][name]["samples"] = m.samples;
      j["sets"][name]["mean"] = m.mean;
      j["sets"][name]["std"] = m.stddev;
    }
    std::ofstream(fs::path(config.out_dir) / "results.json") << j.dump(2) << "\n";
    std::ofstream(fs::path(config.out_dir) / "results.md") << result.markdown;
    writeGrid(config.out_dir, examples);
  }
  return result;
}

}  // namespace lidar_completion

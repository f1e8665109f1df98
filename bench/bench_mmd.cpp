// MMD online: the pruned exact bank search against the early-exit and brute-force searches in the
// same run, on completions of unseen cars by the shipped model (not a test; docs/BENCHMARKS.md).
// Usage: bench_mmd --data data/cars --model models/online_landau.pt [--objects 200]
//        [--brute-objects 20] [--nodes 131072] [--factor 3] [--splat 2] [--threads 2]
//        [--search-threads 1] [--mirror]
// The bank: the complete clouds of every split of the data set (46 cars x 16,384 points for the
// data set of scripts/experiment), and with --mirror their mirror images too (92 cars: near
// duplicates, the hard case for pruning). Prints one JSON object; exits 1 if any search differs.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>

#include "lidar_completion/core/io.h"
#include "lidar_completion/core/latency_summary.h"
#include "lidar_completion/core/reference_bank.h"
#include "lidar_completion/model/completer.h"
#include "lidar_completion/sim/dataset.h"

namespace lc = lidar_completion;
namespace fs = std::filesystem;

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

using Summary = lc::LatencySummary;
using lc::summarize;
std::string json(const Summary& s) {
  return "{\"mean_ms\": " + std::to_string(s.mean) + ", \"p50_ms\": " + std::to_string(s.p50) +
         ", \"p99_ms\": " + std::to_string(s.p99) + ", \"max_ms\": " + std::to_string(s.max) + "}";
}

/// a / b as JSON: null without a measurement (--brute-objects 0), where a / b would be NaN.
std::string ratio(double a, double b) {
  return b > 0 && a > 0 ? std::to_string(a / b) : std::string("null");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Exact MMD bank search: pruned vs early exit vs brute force"};
  std::string data = "data/cars", model = "models/online_landau.pt";
  std::size_t objects = 200, brute_objects = 20;
  lc::ReferenceBankConfig bank_config;
  bank_config.num_threads = 2;
  app.add_option("--data", data, "data set folder (complete clouds of every split form the bank)");
  app.add_option("--model", model, "model that completes the test split's partial clouds");
  app.add_option("--objects", objects, "test objects timed with the pruned search");
  app.add_option("--brute-objects", brute_objects, "of those, timed with all three searches");
  app.add_option("--nodes", bank_config.distance_field_nodes, "distance-field grid nodes");
  app.add_option("--factor", bank_config.completion_cell_factor, "completion grid cell factor");
  app.add_option("--splat", bank_config.completion_splat_cells, "completion splat radius in cells");
  bool mirror = false;
  std::size_t keep_points = 0;
  app.add_option("--bank-points", keep_points,
                 "use only the first N points of every bank cloud (uniform samples)");
  app.add_flag("--mirror", mirror,
               "add every bank car's mirror image (left-right): twice the bank");
  app.add_option("--threads", bank_config.num_threads, "threads for the bank build");
  app.add_option("--search-threads", bank_config.search_threads, "threads per search");
  double gate = 0;
  app.add_option("--gate", gate,
                 "also time the gate's question within(T) (CD-L2, canonical units) per object, "
                 "checked against the exact minimum");
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<lc::PointCloud> clouds;
    std::vector<std::string> names;
    for (const char* split : {"train", "val", "test"}) {
      const fs::path dir = fs::path(data) / split / "complete";
      if (!fs::is_directory(dir))
        throw std::runtime_error(dir.string() +
                                 " missing: make the data set first (scripts/experiment)");
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(dir))
        files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        clouds.push_back(lc::loadPointCloud(f.string()));
        names.push_back(std::string(split) + "/" + f.filename().string());
      }
    }
    if (keep_points > 0) {
      for (auto& c : clouds)
        c.resize(std::min(c.size(), keep_points));
    }
    if (mirror) {
      const std::size_t originals = clouds.size();
      for (std::size_t i = 0; i < originals; ++i) {
        lc::PointCloud flipped = clouds[i];
        for (auto& p : flipped)
          p.y() = -p.y();
        clouds.push_back(std::move(flipped));
        names.push_back(names[i] + " (mirrored)");
      }
    }
    const std::size_t bank_points = clouds.front().size();
    auto t0 = std::chrono::steady_clock::now();
    const lc::ReferenceBank bank(clouds, names, bank_config);
    const double build_ms = msSince(t0);

    lc::CompleterConfig completer_config;
    completer_config.model_path = model;
    completer_config.num_threads = 1;
    auto completer = lc::Completer::load(completer_config);
    const auto reader = lc::DatasetReader::open(data, "test");
    std::mt19937_64 rng(5);
    std::vector<std::size_t> picks(reader.samples().size());
    for (std::size_t i = 0; i < picks.size(); ++i)
      picks[i] = i;
    std::shuffle(picks.begin(), picks.end(), rng);
    picks.resize(std::min(objects, picks.size()));
    std::vector<lc::PointCloud> completions;
    for (std::size_t i : picks)
      completions.push_back(completer->complete(reader.partial(i)));

    std::vector<double> pruned_ms, early_ms, brute_ms, pruned_on_brute_ms, gate_ms, gate_search_ms;
    std::size_t gate_yes = 0, gate_quick = 0;
    double exact_started = 0, exact_completed = 0, second_bounds = 0, field_queries = 0,
           pruned_queries = 0, brute_queries = 0, certified = 0, looked_at = 0;
    std::size_t mismatches = 0;
    for (std::size_t c = 0; c < completions.size(); ++c) {
      lc::ReferenceBank::SearchStats stats;
      t0 = std::chrono::steady_clock::now();
      const auto pruned = bank.closest(completions[c], lc::BankSearch::pruned, &stats);
      pruned_ms.push_back(msSince(t0));
      exact_started += static_cast<double>(stats.exact_started);
      exact_completed += static_cast<double>(stats.exact_completed);
      second_bounds += static_cast<double>(stats.second_bounds);
      field_queries += static_cast<double>(stats.field_queries);
      certified += static_cast<double>(stats.certified);
      looked_at += static_cast<double>(stats.bank_points);
      pruned_queries += static_cast<double>(stats.exact_queries + stats.field_queries);
      if (gate > 0) {
        t0 = std::chrono::steady_clock::now();
        lc::ReferenceBank::SearchStats gate_stats;
        const bool yes = bank.within(completions[c], gate, nullptr, &gate_stats);
        gate_ms.push_back(msSince(t0));
        gate_yes += yes ? 1 : 0;
        gate_quick += yes && gate_stats.field_queries == 0 ? 1 : 0;  // no pruned search ran
        // The previous version in the same run: the pruned search alone.
        t0 = std::chrono::steady_clock::now();
        const bool search_yes = bank.within(completions[c], gate, nullptr, nullptr, false);
        gate_search_ms.push_back(msSince(t0));
        if (yes != (pruned.cd_l2 <= gate) || search_yes != yes)
          ++mismatches;
      }
      if (c < brute_objects) {
        pruned_on_brute_ms.push_back(pruned_ms.back());
        t0 = std::chrono::steady_clock::now();
        const auto early = bank.closest(completions[c], lc::BankSearch::early_exit);
        early_ms.push_back(msSince(t0));
        t0 = std::chrono::steady_clock::now();
        const auto brute = bank.closest(completions[c], lc::BankSearch::brute_force, &stats);
        brute_ms.push_back(msSince(t0));
        brute_queries += static_cast<double>(stats.exact_queries);
        if (brute.index != pruned.index || brute.index != early.index ||
            std::abs(brute.cd_l2 - pruned.cd_l2) > 1e-12 * brute.cd_l2)
          ++mismatches;
      }
    }
    const double n = static_cast<double>(completions.size());
    const Summary pruned = summarize(pruned_ms), early = summarize(early_ms),
                  brute = summarize(brute_ms), pruned_sub = summarize(pruned_on_brute_ms);
    std::cout << "{\n  \"bank_clouds\": " << bank.size() << ", \"bank_points\": " << bank_points
              << ", \"objects\": " << completions.size()
              << ", \"brute_objects\": " << brute_ms.size()
              << ",\n  \"grid_nodes\": " << bank_config.distance_field_nodes
              << ", \"grid_cell\": " << bank.gridCell()
              << ", \"completion_cell_factor\": " << bank_config.completion_cell_factor
              << ", \"index_mb\": " << static_cast<double>(bank.indexBytes()) / 1e6
              << ", \"build_ms\": " << build_ms
              << ", \"build_threads\": " << bank_config.num_threads
              << ", \"search_threads\": " << bank_config.search_threads
              << ",\n  \"pruned\": " << json(pruned)
              << ",\n  \"pruned_on_brute_objects\": " << json(pruned_sub)
              << ",\n  \"gate\": {\"threshold\": " << gate
              << ", \"within_share\": " << static_cast<double>(gate_yes) / n
              << ", \"quick_share\": " << static_cast<double>(gate_quick) / n
              << ", \"ms\": " << (gate > 0 ? json(summarize(gate_ms)) : std::string("null"))
              << ", \"pruned_search_only_ms\": "
              << (gate > 0 ? json(summarize(gate_search_ms)) : std::string("null")) << "}"
              << ",\n  \"early_exit\": " << json(early) << ",\n  \"brute_force\": " << json(brute)
              << ",\n  \"speedup_vs_brute_force\": " << ratio(brute.mean, pruned_sub.mean)
              << ", \"speedup_vs_early_exit\": " << ratio(early.mean, pruned_sub.mean)
              << ",\n  \"per_object\": {\"exact_started\": " << exact_started / n
              << ", \"exact_completed\": " << exact_completed / n
              << ", \"second_bounds\": " << second_bounds / n
              << ", \"field_queries\": " << field_queries / n
              << ", \"certified_share\": " << certified / std::max(1.0, looked_at)
              << ", \"queries_pruned\": " << pruned_queries / n << ", \"queries_brute_force\": "
              << (brute_ms.empty() ? 0.0 : brute_queries / static_cast<double>(brute_ms.size()))
              << "},\n  \"mismatches\": " << mismatches << "\n}\n";
    return mismatches == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "bench_mmd: " << e.what() << "\n";
    return 1;
  }
}

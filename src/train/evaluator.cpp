#include "lidar_completion/train/evaluator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lidar_completion/core/gnuplot.h"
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
      for (double x : v)
        sum += x;
      const double mean = sum / static_cast<double>(v.size());
      for (double x : v)
        sq += (x - mean) * (x - mean);
      m.mean[k] = mean;
      m.stddev[k] = v.size() > 1 ? std::sqrt(sq / static_cast<double>(v.size() - 1)) : 0.0;
      m.samples = std::max(m.samples, v.size());
    }
    return m;
  }
};

/// One evaluated object: the row of objects.csv. Metrics that were not computed are absent.
struct ObjectRow {
  std::string set, name;
  std::size_t points_in = 0;
  double distance_m = std::nan("");
  std::map<std::string, double> metrics;
};

const std::vector<std::string>& objectColumns() {
  // The split's columns, then the low band's (addLowBandMetrics).
  static const std::vector<std::string> columns{"fidelity_x1e3",
                                                "mmd_x1e3",
                                                "cd_l1_x1e3",
                                                "cd_l2_x1e3",
                                                "f1",
                                                "precision",
                                                "recall",
                                                "cd_l1_to_truth_x1e3",
                                                "cd_l1_to_output_x1e3",
                                                "low_recall",
                                                "low_recall_input",
                                                "kept",
                                                "low_kept",
                                                "low_precision"};
  return columns;
}

void writeObjects(const fs::path& path, const std::vector<ObjectRow>& rows) {
  std::ofstream out(path);
  out << "set,name,points_in,distance_m";
  for (const auto& c : objectColumns())
    out << ',' << c;
  out << '\n' << std::setprecision(8);
  for (const auto& r : rows) {
    out << r.set << ',' << r.name << ',' << r.points_in << ',';
    if (std::isfinite(r.distance_m))
      out << r.distance_m;  // unknown: empty, never 0
    for (const auto& c : objectColumns()) {
      out << ',';
      if (r.metrics.count(c))
        out << r.metrics.at(c);
    }
    out << '\n';
  }
}

/// An example of the picture: input, completion and (when known) ground truth, canonical frame.
struct Example {
  std::string title;
  PointCloud input, completion, truth;
};

/// Side (x-y) and top (x-z) views of each example: input, completion and ground truth side by
/// side, one row per example.
void writeGrid(const fs::path& dir, const std::vector<Example>& examples, const std::string& name) {
  if (examples.empty() || !gnuplotAvailable())
    return;
  std::ostringstream gp;
  gp << "set terminal pngcairo size 2000," << 330 * examples.size() << "\nset output '"
     << (dir / (name + ".png")).string() << "'\nset multiplot layout " << examples.size()
     << ",6\nset size ratio -1\nunset key\nset xrange [-0.6:0.6]\n";
  const char* titles[3] = {"input", "completion", "ground truth"};
  const char* colours[3] = {"red", "blue", "black"};
  for (std::size_t e = 0; e < examples.size(); ++e) {
    const PointCloud* clouds[3] = {&examples[e].input, &examples[e].completion, &examples[e].truth};
    const fs::path data = dir / (name + "_" + std::to_string(e) + ".dat");
    std::ofstream out(data);
    for (int k = 0; k < 3; ++k) {
      for (const auto& p : *clouds[k])
        out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      out << "\n\n";  // one gnuplot index per cloud
    }
    for (int view = 0; view < 2; ++view) {
      gp << "set yrange [" << (view == 0 ? "-0.35:0.35" : "-0.45:0.45") << "]\n";
      for (int k = 0; k < 3; ++k) {
        gp << "set title \"" << (k == 0 ? examples[e].title + ": " : std::string()) << titles[k]
           << (view == 0 ? " (side)" : " (top)") << "\"\n";
        if (clouds[k]->empty()) {
          gp << "plot NaN\n";
          continue;
        }
        gp << "plot '" << data.string() << "' index " << k << " using 1:" << (view == 0 ? 2 : 3)
           << " with dots lc rgb '" << colours[k] << "'\n";
      }
    }
  }
  gp << "unset multiplot\n";
  runGnuplot((dir / (name + ".gp")).string(), gp.str(), /*quiet=*/true);
}

/// Four objects at the 10th, 40th, 70th and 95th percentile of the input point counts.
std::vector<std::size_t> spreadOfPointCounts(const std::vector<ObjectRow>& rows, std::size_t begin,
                                             std::size_t end) {
  std::vector<std::size_t> order;
  for (std::size_t i = begin; i < end; ++i)
    order.push_back(i);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return rows[a].points_in < rows[b].points_in; });
  std::vector<std::size_t> picked;
  if (order.empty())
    return picked;
  for (double q : {0.95, 0.7, 0.4, 0.1}) {
    const std::size_t i =
        order[static_cast<std::size_t>(q * static_cast<double>(order.size() - 1))];
    if (std::find(picked.begin(), picked.end(), i) == picked.end())
      picked.push_back(i);
  }
  return picked;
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

namespace {

/// What the sets of one evaluation share: the model, the bank, the per-object rows, the
/// picture's examples.
struct EvalContext {
  explicit EvalContext(const EvalConfig& c)
      : config(c),  // the ground truth's name checked before the model loads
        complete_surface(parseCompleteSurface(c.complete_surface, "complete_surface")) {}
  const EvalConfig& config;
  const CompleteSurface complete_surface;
  std::unique_ptr<Completer> completer;
  std::unique_ptr<ReferenceBank> bank;
  NearestNeighborConfig nn;
  std::vector<ObjectRow> rows;
  std::map<std::string, std::vector<Example>> examples;  ///< per set

  std::size_t limit(std::size_t available) const {
    return config.limit > 0
               ? std::min<std::size_t>(available, static_cast<std::size_t>(config.limit))
               : available;
  }
  /// `proportions()` for a box_input model; nothing for the others, which do not read a box (so
  /// that their evaluation reads no box file).
  template <class Proportions>
  std::optional<BoxProportions> boxFor(Proportions&& proportions) const {
    if (!completer->manifest().network.box_input)
      return std::nullopt;
    return proportions();
  }
  /// Completes `partial`, measures Fidelity (and MMD with `use_bank`), appends the row.
  PointCloud completeAndMeasure(const PointCloud& partial, const std::optional<BoxProportions>& box,
                                ObjectRow row, bool use_bank) {
    const PointCloud out = completer->complete(partial, box);
    row.points_in = partial.size();
    row.metrics["fidelity_x1e3"] = 1e3 * fidelity(partial, out, nn);
    if (use_bank && bank)
      row.metrics["mmd_x1e3"] = 1e3 * bank->closest(out).cd_l2;
    rows.push_back(std::move(row));
    return out;
  }
  /// Means and spreads of the rows from `first` on.
  SetMetrics summarize(std::size_t first) const {
    Accumulator acc;
    for (std::size_t i = first; i < rows.size(); ++i) {
      for (const auto& [k, v] : rows[i].metrics)
        acc.add(k, v);
      acc.add("input_points", static_cast<double>(rows[i].points_in));
    }
    return acc.finish();
  }
};

/// Where the wheels are judged, the truth's lowest band (metrics.h lowBandTop): low_recall and
/// low_recall_input are the shares of the band's truth within tau of the output and of the input;
/// kept and low_kept the shares of the truth the input covers (all of it, the band's) that the
/// output covers too (absent when the input covers none); low_precision the share of the
/// output's points in the band within tau of the truth (absent when it has none there): a
/// completion that draws the body side over the wheel arches keeps what it is shown there but
/// loses precision.
void addLowBandMetrics(std::map<std::string, double>& metrics, const PointCloud& partial,
                       const PointCloud& out, const PointCloud& gt, double tau,
                       const NearestNeighborConfig& nn) {
  // One search of the whole truth for each mask; the band's masks are their rows in the band.
  const std::vector<bool> shown = coveredPoints(partial, gt, tau, nn);
  const std::vector<bool> drawn = coveredPoints(out, gt, tau, nn);
  const double top = lowBandTop(gt);
  std::vector<bool> band_shown, band_drawn;
  for (std::size_t k = 0; k < gt.size(); ++k) {
    if (gt[k].y() <= top) {  // pointsBelow's test
      band_shown.push_back(shown[k]);
      band_drawn.push_back(drawn[k]);
    }
  }
  for (const auto& [name, share] : {std::pair{"kept", keptShare(shown, drawn)},
                                    std::pair{"low_kept", keptShare(band_shown, band_drawn)}}) {
    if (std::isfinite(share))
      metrics[name] = share;
  }
  metrics["low_recall"] = trueShare(band_drawn);
  metrics["low_recall_input"] = trueShare(band_shown);
  const double precision = lowBandPrecision(out, gt, tau, nn);
  if (std::isfinite(precision))
    metrics["low_precision"] = precision;
}

SetMetrics evaluateSplit(EvalContext& ctx) {
  const EvalConfig& config = ctx.config;
  const DatasetReader reader =
      DatasetReader::open(config.dataset, config.split, ctx.complete_surface);
  if (reader.samples().empty())
    throw std::runtime_error(config.dataset + ": no views in split " + config.split);
  const std::size_t n = ctx.limit(reader.samples().size()), first = ctx.rows.size();
  for (std::size_t i = 0; i < n; ++i) {
    const DatasetSample& s = reader.samples()[i];
    const PointCloud partial = reader.partial(i), gt = reader.complete(i);
    const PointCloud out = ctx.completeAndMeasure(
        partial, ctx.boxFor([&] { return reader.boxProportions(i); }),
        {config.split, s.mesh_id + "/" + std::to_string(s.view), 0, s.distance, {}}, false);
    const ChamferMetrics m = chamferMetrics(out, gt, config.tau, ctx.nn);
    auto& metrics = ctx.rows.back().metrics;
    metrics["cd_l1_x1e3"] = 1e3 * m.cd_l1;
    metrics["cd_l2_x1e3"] = 1e3 * m.cd_l2;
    metrics["f1"] = m.f_score;
    metrics["precision"] = m.precision;  // F1's parts: output near the truth, truth covered
    metrics["recall"] = m.recall;
    metrics["cd_l1_to_truth_x1e3"] = 1e3 * m.cd_l1_to_truth;  // CD-L1's halves
    metrics["cd_l1_to_output_x1e3"] = 1e3 * m.cd_l1_to_output;
    addLowBandMetrics(metrics, partial, out, gt, config.tau, ctx.nn);
  }
  for (std::size_t r : spreadOfPointCounts(ctx.rows, first, ctx.rows.size())) {
    const PointCloud partial = reader.partial(r - first);
    const auto box = ctx.boxFor([&] { return reader.boxProportions(r - first); });
    ctx.examples[config.split].push_back({std::to_string(partial.size()) + " pts", partial,
                                          ctx.completer->complete(partial, box),
                                          reader.complete(r - first)});
  }
  return ctx.summarize(first);
}

/// The last `depth` components of an absolute path ("clear005/cars"), or all of it when it has no
/// more.
std::string pathTail(const fs::path& path, std::size_t depth) {
  std::vector<fs::path> parts(path.begin(), path.end());  // parts[0] is the root "/"
  if (depth + 1 >= parts.size())
    return path.string();
  fs::path tail;
  for (std::size_t k = parts.size() - depth; k < parts.size(); ++k)
    tail /= parts[k];
  return tail.string();
}

/// "kitti:<folder>" per --kitti folder; a folder whose name another one shares gets its parents'
/// names until it differs (kitti:cars and kitti:clear005/cars stay two sets). Throws
/// std::invalid_argument for the same folder given twice.
std::vector<std::string> kittiSetNames(const std::vector<std::string>& dirs) {
  std::vector<fs::path> paths;
  for (const auto& d : dirs) {
    fs::path p = fs::weakly_canonical(fs::absolute(fs::path(d)));
    if (p.filename().empty())  // "cars/": its name is the folder's
      p = p.parent_path();
    if (std::find(paths.begin(), paths.end(), p) != paths.end())
      throw std::invalid_argument("eval: --kitti " + d + " is given twice");
    paths.push_back(p);
  }
  std::vector<std::string> names;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    std::size_t depth = 1;  // ends: distinct absolute paths differ at their full length
    const auto clashes = [&] {
      for (std::size_t j = 0; j < paths.size(); ++j)
        if (j != i && pathTail(paths[j], depth) == pathTail(paths[i], depth))
          return true;
      return false;
    };
    while (clashes())
      ++depth;
    names.push_back("kitti:" + pathTail(paths[i], depth));
  }
  return names;
}

SetMetrics evaluateKittiSet(EvalContext& ctx, const std::string& dir, const std::string& name) {
  const KittiCarSet set = KittiCarSet::open(dir);
  std::map<std::string, PointCloud> completion_by_id;
  const std::size_t n = ctx.limit(set.cars.size()), first = ctx.rows.size();
  for (std::size_t i = 0; i < n; ++i) {
    const KittiCar& car = set.cars[i];
    const CanonicalFrame frame = CanonicalFrame::fromCorners(car.corners);
    const PointCloud partial = frame.toCanonical(set.cloud(i));
    const double distance = std::hypot(frame.center().x(), frame.center().y());
    completion_by_id[car.id] = ctx.completeAndMeasure(
        partial, ctx.boxFor([&] { return BoxProportions::ofCorners(car.corners); }),
        {name, car.id, 0, distance, {}}, true);
  }
  std::vector<std::vector<PointCloud>> tracks;
  std::size_t pairs = 0;
  for (const auto& ids : set.tracklets) {
    std::vector<PointCloud> track;
    for (const auto& id : ids) {
      if (completion_by_id.count(id))
        track.push_back(completion_by_id[id]);
    }
    pairs += track.size() > 1 ? track.size() - 1 : 0;
    tracks.push_back(track);
  }
  for (std::size_t r : spreadOfPointCounts(ctx.rows, first, ctx.rows.size())) {
    const std::string& id = ctx.rows[r].name;
    ctx.examples[name].push_back(
        {std::to_string(ctx.rows[r].points_in) + " pts", {}, completion_by_id[id], {}});
    const auto it = std::find_if(set.cars.begin(), set.cars.end(),
                                 [&](const KittiCar& c) { return c.id == id; });
    ctx.examples[name].back().input =
        CanonicalFrame::fromCorners(it->corners)
            .toCanonical(set.cloud(static_cast<std::size_t>(it - set.cars.begin())));
  }
  SetMetrics m = ctx.summarize(first);
  // Consistency needs a track seen twice: absent otherwise, never 0.
  if (pairs > 0)
    m.mean["consistency_x1e3"] = 1e3 * consistency(tracks);
  return m;
}

void writeResults(const EvalConfig& config, const EvalResult& result, const EvalContext& ctx) {
  fs::create_directories(config.out_dir);
  nlohmann::json j;
  j["model"] = config.model_path;
  j["seconds"] = result.seconds;
  j["complete_surface"] = config.complete_surface;
  j["surface_projection_radius"] = config.surface_projection.radius;
  j["surface_projection_mirror"] = config.surface_projection.mirror;
  for (const auto& [name, m] : result.sets) {
    j["sets"][name]["samples"] = m.samples;
    j["sets"][name]["mean"] = m.mean;
    j["sets"][name]["std"] = m.stddev;
  }
  std::ofstream(fs::path(config.out_dir) / "results.json") << j.dump(2) << "\n";
  std::ofstream(fs::path(config.out_dir) / "results.md") << result.markdown;
  writeObjects(fs::path(config.out_dir) / "objects.csv", ctx.rows);
  // grid.png: the split's views; grid_<set>.png for the KITTI-layout and real sets.
  for (const auto& [set, examples] : ctx.examples) {
    std::string file = set == config.split ? "grid" : "grid_" + set;
    std::replace(file.begin(), file.end(), ':', '_');
    std::replace(file.begin(), file.end(), '/', '_');  // kitti:clear005/cars
    writeGrid(config.out_dir, examples, file);
  }
}

}  // namespace

EvalResult evaluate(const EvalConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  EvalContext ctx(config);
  CompleterConfig cc;
  cc.model_path = config.model_path;
  cc.num_threads = config.num_threads;
  cc.surface_projection = config.surface_projection;
  ctx.completer = Completer::load(cc);
  ctx.nn.num_threads = config.num_threads;
  EvalResult result;
  std::string bank_dir = config.bank;
  if (bank_dir.empty() && !config.dataset.empty())
    bank_dir = (fs::path(config.dataset) / "train" / "complete").string();
  if (!bank_dir.empty() && (!config.kitti_sets.empty() || !config.real_scans.empty())) {
    ReferenceBankConfig bank_config;
    bank_config.num_threads = std::max(1, config.num_threads);
    bank_config.search_threads = bank_config.num_threads;
    ctx.bank = std::make_unique<ReferenceBank>(ReferenceBank::loadDirectory(bank_dir, bank_config));
  }
  if (!config.dataset.empty())
    result.sets[config.split] = evaluateSplit(ctx);
  const std::vector<std::string> kitti_names = kittiSetNames(config.kitti_sets);
  for (std::size_t i = 0; i < config.kitti_sets.size(); ++i)
    result.sets[kitti_names[i]] = evaluateKittiSet(ctx, config.kitti_sets[i], kitti_names[i]);
  if (!config.real_scans.empty()) {
    const std::size_t first = ctx.rows.size();
    for (const auto& path : config.real_scans) {
      const PointCloud partial = loadPointCloud(path);
      const PointCloud out = ctx.completeAndMeasure(
          partial, std::nullopt, {"real", fs::path(path).stem().string(), 0, std::nan(""), {}},
          true);
      ctx.examples["real"].push_back({fs::path(path).stem().string(), partial, out, {}});
    }
    result.sets["real"] = ctx.summarize(first);
  }
  std::ostringstream md;
  md << std::fixed << std::setprecision(3);
  md << "| set | samples | metric | mean | std |\n|---|---|---|---|---|\n";
  for (const auto& [name, m] : result.sets) {
    for (const auto& [k, v] : m.mean)
      md << "| " << name << " | " << m.samples << " | " << k << " | " << v << " | "
         << (m.stddev.count(k) ? m.stddev.at(k) : 0.0) << " |\n";
  }
  result.markdown = md.str();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!config.out_dir.empty())
    writeResults(config, result, ctx);
  return result;
}

}  // namespace lidar_completion

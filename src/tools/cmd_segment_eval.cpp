// lidar_completion segment-eval: car precision and recall of the cluster segmenter on a
// simulated drive with street clutter, per distance band.
#include <fstream>
#include <iostream>

#include "commands.h"
#include "json_output.h"
#include "library_options.h"
#include "lidar_completion/sim/segmenter_evaluation.h"
#include "progress.h"

namespace lidar_completion::tools {
namespace {

nlohmann::json bandJson(const SegmenterBand& b) {
  return {{"min_distance", b.min_distance},
          {"max_distance", b.max_distance},
          {"cars_visible", b.cars_visible},
          {"cars_found", b.cars_found},
          {"vehicle_segments", b.vehicle_segments},
          {"true_vehicles", b.true_vehicles},
          {"other_segments", b.other_segments},
          {"precision", b.precision()},
          {"recall", b.recall()}};
}

void writeRecords(const std::string& path, const std::vector<SegmentRecord>& records) {
  std::ofstream out(path);
  if (!out)
    throw UserError("cannot write " + path);
  out << "frame,truth,vehicle,score,distance,points,point_ratio,length,width,height,top_drop,"
         "facing\n";
  for (const auto& r : records) {
    const ClusterEvidence& e = r.evidence;
    out << r.frame << ',' << r.truth << ',' << r.vehicle << ',' << r.vehicle_score << ','
        << e.distance << ',' << e.points << ',' << e.point_ratio << ',' << e.length << ','
        << e.width << ',' << e.height << ',' << e.top_drop << ',' << e.facing << '\n';
  }
}

}  // namespace

Command addSegmentEvalCommand(CLI::App& app) {
  struct Options : LibraryOptions {
    DriveConfig drive;
    ClusterSegmenterConfig segmenter;
    SegmenterEvaluationConfig evaluation;
    std::size_t first = 0;
    bool no_clutter = false;
    std::string records;
    std::string calibration =
        std::string(LC_PACKAGE_DIR) + "/config/sensors/hdl64e_s2.1_calibration.json";
  };
  auto opt = std::make_shared<Options>();
  opt->splits = {"test"};
  opt->drive.frames = 40;
  opt->drive.seed = 2;
  CLI::App* cmd = app.add_subcommand(
      "segment-eval",
      "Car precision and recall of the cluster segmenter (ground, clusters, vehicle score) on a "
      "simulated drive with pedestrians, hedges, garden walls and buildings; prints JSON");
  addLibraryOptions(cmd, *opt);
  cmd->add_option("--frames", opt->drive.frames, "Sweeps to score (default 40)");
  cmd->add_option("--first", opt->first, "First sweep (default 0)");
  cmd->add_option("--seed", opt->drive.seed, "Drive seed (default 2)");
  cmd->add_flag("--no-clutter", opt->no_clutter, "Cars and poles only");
  cmd->add_option("--bands", opt->evaluation.band_edges,
                  "Distance band edges, metres (default 0 10 20 30)");
  cmd->add_option("--min-vehicle-score", opt->segmenter.min_vehicle_score,
                  "Vehicle score threshold in [0, 1] (default 0.5; 0 = every cluster)");
  cmd->add_option("--cluster-tolerance", opt->segmenter.cluster_tolerance,
                  "Euclidean cluster tolerance, metres (default 0.5)");
  cmd->add_option("--split-levels", opt->segmenter.split_levels,
                  "Re-clusterings of a cluster too large for a vehicle (default 2; 0 = none)");
  cmd->add_option("--min-cluster-points", opt->segmenter.min_cluster_points,
                  "Smallest cluster (default 20)");
  cmd->add_option("--records", opt->records,
                  "Also write every segment's evidence, score and truth to this CSV");
  cmd->add_option("--threads", opt->drive.lidar.num_threads, "Ray-casting threads (default 1)");
  cmd->add_option("--calibration", opt->calibration,
                  "LiDAR calibration JSON (default: HDL-64E S2.1)");
  return [opt]() {
    opt->drive.clutter = !opt->no_clutter;
    opt->drive.frames += opt->first;
    const std::vector<LaserCalibration> lasers =
        validateAndLoadLasers(opt->drive, opt->calibration);
    try {
      opt->segmenter.validate();
      opt->evaluation.validate();
    } catch (const std::invalid_argument& e) {
      throw UserError(e.what());
    }
    const MeshLibrary library = loadLibrary(*opt);
    std::vector<const LibraryMesh*> meshes;
    for (const auto& m : library.meshes())
      meshes.push_back(&m);
    const DriveSimulator drive(meshes, lasers, opt->drive);
    const SegmenterEvaluation result = evaluateClusterSegmenter(
        drive, opt->first, opt->drive.frames - opt->first, opt->segmenter, opt->evaluation);
    if (!opt->records.empty())
      writeRecords(opt->records, result.segments);
    nlohmann::json bands = nlohmann::json::array();
    for (const auto& b : result.bands)
      bands.push_back(bandJson(b));
    printJson({{"frames", result.frames},
               {"seed", opt->drive.seed},
               {"clutter", opt->drive.clutter},
               {"meshes", meshes.size()},
               {"min_vehicle_score", opt->segmenter.min_vehicle_score},
               {"bands", bands},
               {"total", bandJson(result.total)}});
    return kOk;
  };
}

}  // namespace lidar_completion::tools

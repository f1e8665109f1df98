// lidar_completion segment-eval: car precision and recall of the cluster segmenter on a
// simulated drive with street clutter, per distance band; with --model, what the fitted boxes
// cost the completion against the cars' true boxes.
#include <fstream>
#include <iostream>
#include <map>

#include "commands.h"
#include "json_output.h"
#include "library_options.h"
#include "lidar_completion/core/latency_summary.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/model/completer.h"
#include "lidar_completion/sim/scene.h"
#include "lidar_completion/sim/segmenter_evaluation.h"
#include "progress.h"
#include "true_cars.h"

namespace lidar_completion::tools {
namespace {

/// A car segment's box error and, with a model, its completion's CD-L1 x1e3 against the true car
/// (sensor frame, divided by the true length as the canonical frame does) from the fitted box and
/// from the true box.
struct CarBoxRecord {
  BoxError error;
  double cd_l1_fitted = -1, cd_l1_true = -1;
  double cd_l1_reversed = -1;  ///< from the true box turned by 180 degrees: the heading's cost
  double f1_fitted = -1, f1_true = -1;
};

PointCloud completeInBox(Completer& completer, const PointCloud& points, const OrientedBox& box) {
  const CanonicalFrame frame = CanonicalFrame::fromBox(box);
  return frame.fromCanonical(
      completer.complete(frame.toCanonical(points), BoxProportions::of(box)));
}

/// Box errors (and completions, with a completer) of one frame's car segments, keyed by the
/// index of their record in `records`.
void measureCarBoxes(const DriveFrame& frame, const ClusterSegmentation& segmentation,
                     const std::vector<SegmentRecord>& added, std::size_t first_record,
                     Completer* completer, TrueClouds& clouds,
                     std::map<std::size_t, CarBoxRecord>& out) {
  for (std::size_t r = 0; r < added.size(); ++r) {
    const SegmentRecord& record = added[r];
    if (record.truth != "car")
      continue;
    const Segment& segment = segmentation.segments[static_cast<std::size_t>(record.segment)];
    const SceneObject& car = frame.objects[static_cast<std::size_t>(record.car)];
    CarBoxRecord box_record;
    box_record.error = boxError(segment.box, car.box);
    if (completer) {
      const PointCloud points = segmentPoints(frame.sweep.points, segment);
      const TrueCar truth(car, clouds);
      const ChamferMetrics fitted = truth.score(completeInBox(*completer, points, segment.box));
      const ChamferMetrics given = truth.score(completeInBox(*completer, points, car.box));
      OrientedBox reversed = car.box;
      reversed.yaw += M_PI;
      box_record.cd_l1_reversed =
          truth.score(completeInBox(*completer, points, reversed)).cd_l1 * 1e3;
      box_record.cd_l1_fitted = fitted.cd_l1 * 1e3;
      box_record.cd_l1_true = given.cd_l1 * 1e3;
      box_record.f1_fitted = fitted.f_score;
      box_record.f1_true = given.f_score;
    }
    out[first_record + r] = box_record;
  }
}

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

/// Every segment's evidence; car segments also their box error and completion scores (empty
/// fields elsewhere, -1 where no model was given).
void writeRecords(const std::string& path, const std::vector<SegmentRecord>& records,
                  const std::map<std::size_t, CarBoxRecord>& boxes) {
  std::ofstream out(path);
  if (!out)
    throw UserError("cannot write " + path);
  out << "frame,truth,vehicle,score,distance,points,point_ratio,length,width,height,top_drop,"
         "facing,box_along,box_across,box_yaw_deg,box_reversed,box_length_error,box_width_error,"
         "cd_l1_fitted_box,cd_l1_true_box,cd_l1_true_box_reversed,f1_fitted_box,f1_true_box\n";
  for (std::size_t k = 0; k < records.size(); ++k) {
    const SegmentRecord& r = records[k];
    const ClusterEvidence& e = r.evidence;
    out << r.frame << ',' << r.truth << ',' << r.vehicle << ',' << r.vehicle_score << ','
        << e.distance << ',' << e.points << ',' << e.point_ratio << ',' << e.length << ','
        << e.width << ',' << e.height << ',' << e.top_drop << ',' << e.facing;
    const auto box = boxes.find(k);
    if (box == boxes.end()) {
      out << ",,,,,,,,,,,\n";
      continue;
    }
    const BoxError& b = box->second.error;
    const CarBoxRecord& c = box->second;
    out << ',' << b.along << ',' << b.across << ',' << b.yaw_deg << ',' << b.reversed << ','
        << b.length << ',' << b.width << ',' << c.cd_l1_fitted << ',' << c.cd_l1_true << ','
        << c.cd_l1_reversed << ',' << c.f1_fitted << ',' << c.f1_true << '\n';
  }
}

double median(const std::vector<double>& v) {
  return summarize(v).p50;
}

double mean(const std::vector<double>& v) {
  return summarize(v).mean;
}

/// Over the car segments called vehicles: medians of the box errors (the offset along the car
/// absolute, the others signed), the share of reversed headings and, with a model, the
/// completions' means.
nlohmann::json boxSummary(const std::vector<SegmentRecord>& records,
                          const std::map<std::size_t, CarBoxRecord>& boxes, bool completed) {
  std::vector<double> along, across, yaw, length, width, fitted, given, reversed, f1_fitted,
      f1_given, heading_reversed;
  for (const auto& [k, c] : boxes) {
    if (!records[k].vehicle)
      continue;
    along.push_back(std::fabs(c.error.along));
    across.push_back(c.error.across);
    yaw.push_back(c.error.yaw_deg);
    length.push_back(c.error.length);
    width.push_back(c.error.width);
    fitted.push_back(c.cd_l1_fitted);
    given.push_back(c.cd_l1_true);
    reversed.push_back(c.cd_l1_reversed);
    heading_reversed.push_back(c.error.reversed);
    f1_fitted.push_back(c.f1_fitted);
    f1_given.push_back(c.f1_true);
  }
  nlohmann::json j = {{"car_segments", along.size()},
                      {"median_abs_along_m", median(along)},
                      {"median_across_m", median(across)},
                      {"median_yaw_error_deg", median(yaw)},
                      {"median_length_error_m", median(length)},
                      {"median_width_error_m", median(width)},
                      {"share_reversed", mean(heading_reversed)}};
  if (completed) {
    j["cd_l1_x1e3_fitted_box"] = mean(fitted);
    j["cd_l1_x1e3_true_box"] = mean(given);
    j["cd_l1_x1e3_true_box_reversed"] = mean(reversed);
    j["f1_fitted_box"] = mean(f1_fitted);
    j["f1_true_box"] = mean(f1_given);
  }
  return j;
}

}  // namespace

Command addSegmentEvalCommand(CLI::App& app) {
  struct Options : LibraryOptions {
    DriveConfig drive;
    ClusterSegmenterConfig segmenter;
    SegmenterEvaluationConfig evaluation;
    std::size_t first = 0;
    bool no_clutter = false;
    bool no_vehicle_boxes = false;
    std::string records;
    std::string model;
    std::string complete_surface = "mesh";
    SurfaceProjectionConfig surface_projection;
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
  cmd->add_flag("--no-vehicle-boxes", opt->no_vehicle_boxes,
                "Vehicles keep the smallest box around their points (the segmenter before "
                "session 19)");
  VehicleBoxConfig& vb = opt->segmenter.vehicle_box;
  cmd->add_option("--prior-length", vb.prior_length,
                  "Vehicle boxes: length a partly seen vehicle is grown to, m (default 4.4)");
  cmd->add_option("--prior-width", vb.prior_width,
                  "Vehicle boxes: width a partly seen vehicle is grown to, m (default 1.95)");
  cmd->add_option("--min-seen-length", vb.min_seen_length,
                  "Vehicle boxes: a shorter visible length is grown, m (default 3.6)");
  cmd->add_option("--min-seen-width", vb.min_seen_width,
                  "Vehicle boxes: a narrower visible width is grown, m (default 1.6)");
  cmd->add_flag("--occlusion-aware-length", vb.occlusion_aware_length,
                "Vehicle boxes: a short length grown only where the sweep shows the vehicle may "
                "continue unseen (config/clusters.yaml's vehicle_box/occlusion_aware_length)");
  cmd->add_option("--heading-band", vb.heading_band,
                  "Vehicle boxes: the heading is fitted to the lowest this share of a cluster's "
                  "height (default 0.5; 1: every point)");
  cmd->add_option("--heading-min-distance", vb.heading_min_distance,
                  "Vehicle boxes: the L-shape closeness criterion's d0, m (default 0.1)");
  cmd->add_option("--max-end-view-length", vb.max_end_view_length,
                  "Vehicle boxes: a cluster at most this long is seen end-on, m (default 2.4)");
  cmd->add_option("--min-end-face-width", vb.min_end_face_width,
                  "Vehicle boxes: a short length is grown away from the sensor when this much "
                  "width is seen, m (default 1.3)");
  cmd->add_option("--seen-length-margin", vb.seen_length_margin,
                  "Vehicle boxes: added to a length seen whole, m (default 0.08)");
  cmd->add_option("--seen-width-margin", vb.seen_width_margin,
                  "Vehicle boxes: added to a width seen whole, m (default 0.045)");
  cmd->add_option("--records", opt->records,
                  "Also write every segment's evidence, score and truth to this CSV");
  cmd->add_option("--model", opt->model,
                  "Also complete each car's segment with its fitted box and with its true box "
                  "and score both against the true car (CD-L1, F1)");
  cmd->add_option("--complete-surface", opt->complete_surface,
                  "With --model: score against every triangle of the true car's mesh (mesh, "
                  "default) or its visible surface (visible)")
      ->check(CLI::IsMember({"mesh", "visible"}));
  addSurfaceProjectionOptions(cmd, opt->surface_projection);
  cmd->add_option("--threads", opt->drive.lidar.num_threads, "Ray-casting threads (default 1)");
  cmd->add_option("--calibration", opt->calibration,
                  "LiDAR calibration JSON (default: HDL-64E S2.1)");
  return [opt]() {
    opt->drive.clutter = !opt->no_clutter;
    opt->segmenter.vehicle_boxes = !opt->no_vehicle_boxes;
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
    const std::vector<const LibraryMesh*> meshes = library.all();
    std::unique_ptr<Completer> completer;
    if (!opt->model.empty()) {
      CompleterConfig cc;
      cc.model_path = opt->model;
      cc.surface_projection = opt->surface_projection;
      completer = Completer::load(cc);
    }
    const DriveSimulator drive(meshes, lasers, opt->drive);
    std::map<std::size_t, CarBoxRecord> boxes;
    TrueClouds true_clouds(parseCompleteSurface(opt->complete_surface, "--complete-surface"));
    std::size_t records_before = 0;
    const SegmenterEvaluation result = evaluateClusterSegmenter(
        drive, opt->first, opt->drive.frames - opt->first, opt->segmenter, opt->evaluation,
        [&](const DriveFrame& frame, const ClusterSegmentation& segmentation,
            const std::vector<SegmentRecord>& added) {
          measureCarBoxes(frame, segmentation, added, records_before, completer.get(), true_clouds,
                          boxes);
          records_before += added.size();
        });
    if (!opt->records.empty())
      writeRecords(opt->records, result.segments, boxes);
    nlohmann::json bands = nlohmann::json::array();
    for (const auto& b : result.bands)
      bands.push_back(bandJson(b));
    printJson({{"frames", result.frames},
               {"seed", opt->drive.seed},
               {"clutter", opt->drive.clutter},
               {"meshes", meshes.size()},
               {"min_vehicle_score", opt->segmenter.min_vehicle_score},
               {"bands", bands},
               {"total", bandJson(result.total)},
               {"complete_surface", opt->complete_surface},
               {"car_boxes", boxSummary(result.segments, boxes, completer != nullptr)}});
    return kOk;
  };
}

}  // namespace lidar_completion::tools

// lidar_completion complete: one object (or a PCN KITTI-layout folder) completed without ROS, by
// the same CompletionPipeline the node runs.
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "json_output.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/core/reference_bank.h"
#include "lidar_completion/model/pipeline.h"
#include "lidar_completion/sim/kitti.h"

namespace lidar_completion::tools {
namespace {

namespace fs = std::filesystem;

struct CompleteOptions {
  std::string model, in, out, box_file, bank;
  std::vector<double> box_center, box_size;
  double box_yaw = 0;
  bool canonical = false;
  bool keep_measured = false;
  bool point_support = false;
  bool smallest_box = false;
  int threads = 2;
  SurfaceProjectionConfig surface_projection;
};

/// PCD, PLY or a KITTI velodyne .bin (x y z of float32 x, y, z, reflectance).
PointCloud readInput(const std::string& path) {
  if (fs::path(path).extension() == ".bin")
    return readKittiVelodyne(path).points;
  return loadPointCloud(path);
}

std::optional<OrientedBox> boxFromOptions(const CompleteOptions& o) {
  if (!o.box_file.empty())
    return OrientedBox::fromCorners(readBoxCorners(o.box_file));
  if (o.box_center.empty() && o.box_size.empty())
    return std::nullopt;  // fitted, as the node does
  if (o.box_center.size() != 3 || o.box_size.size() != 3) {
    throw UserError(
        "--box-center and --box-size need each other, three numbers each (x,y,z and l,w,h)");
  }
  OrientedBox box;
  box.center = {o.box_center[0], o.box_center[1], o.box_center[2]};
  box.length = o.box_size[0], box.width = o.box_size[1], box.height = o.box_size[2];
  box.yaw = o.box_yaw;
  if (!box.usable() || !std::isfinite(box.length + box.width + box.height)) {
    throw UserError("the box needs a finite centre and yaw and positive, finite sizes");
  }
  return box;
}

nlohmann::json resultJson(const ObjectResult& r) {
  auto optional = [](double v) { return v >= 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"status", statusName(r.status)},
          {"message", r.message},
          {"points_in", r.points_in},
          {"points_out", r.points_out},
          {"points_measured", r.points_measured},
          {"fidelity", optional(r.fidelity)},
          {"mmd", optional(r.mmd)},
          {"inference_ms", r.inference_ms},
          {"box",
           {{"center", {r.box.center.x(), r.box.center.y(), r.box.center.z()}},
            {"size", {r.box.length, r.box.width, r.box.height}},
            {"yaw", r.box.yaw}}}};
}

/// Writes the completion in the input's frame, or in the canonical frame of its box; with kept
/// measured points, a `measured` field (1 measured, 0 network) says which point is which; with
/// point support, seen_distance and mirror_distance (metres, whatever the frame written).
void writeCompletion(const std::string& path, const ObjectResult& r, const CompleteOptions& o) {
  const PointCloud cloud =
      o.canonical ? CanonicalFrame::fromBox(r.box).toCanonical(r.completed) : r.completed;
  std::vector<ExtraField> fields;
  if (o.keep_measured)
    fields.push_back({"measured", r.measuredMask()});
  if (o.point_support) {
    fields.push_back({"seen_distance", r.seen_distance});
    fields.push_back({"mirror_distance", r.mirror_distance});
  }
  savePointCloud(path, cloud, fields);
}

CompletionPipeline makePipeline(const CompleteOptions& o) {
  CompleterConfig cc;
  cc.model_path = o.model;
  cc.num_threads = o.threads;
  cc.surface_projection = o.surface_projection;
  std::shared_ptr<const ReferenceBank> bank;
  if (!o.bank.empty()) {
    ReferenceBankConfig bc;
    bc.num_threads = bc.search_threads = o.threads;
    bank = std::make_shared<const ReferenceBank>(ReferenceBank::loadDirectory(o.bank, bc));
  }
  PipelineConfig pc;
  pc.max_points = 10'000'000;  // a user's file may be a dense scan: subsampled by the model
  pc.keep_measured_points = o.keep_measured;
  pc.point_support = o.point_support;
  pc.fit_vehicle_boxes = !o.smallest_box;
  return CompletionPipeline(Completer::load(cc), bank, pc);
}

int completeFolder(const CompleteOptions& o) {
  const KittiCarSet set = KittiCarSet::open(o.in);
  CompletionPipeline pipeline = makePipeline(o);
  const fs::path out_dir = o.out.empty() ? fs::path(o.in) / "completions" : fs::path(o.out);
  fs::create_directories(out_dir);
  nlohmann::json objects = nlohmann::json::array();
  std::size_t completed = 0;
  for (std::size_t i = 0; i < set.cars.size(); ++i) {
    const ObjectResult r =
        pipeline.process(set.cloud(i), OrientedBox::fromCorners(set.cars[i].corners), -1);
    nlohmann::json j = resultJson(r);
    j["id"] = set.cars[i].id;
    if (r.completedOk()) {
      const fs::path file = out_dir / (set.cars[i].id + ".pcd");
      writeCompletion(file.string(), r, o);
      j["out"] = file.string();
      ++completed;
    }
    objects.push_back(j);
  }
  printJson({{"in", o.in},
             {"out", out_dir.string()},
             {"objects", objects},
             {"completed", completed},
             {"cars", set.cars.size()}});
  return completed == set.cars.size() ? kOk : kFailure;
}

int completeOne(const CompleteOptions& o) {
  const PointCloud points = readInput(o.in);
  const std::optional<OrientedBox> box = boxFromOptions(o);
  CompletionPipeline pipeline = makePipeline(o);
  const ObjectResult r = pipeline.process(points, box, -1);
  nlohmann::json j = resultJson(r);
  j["in"] = o.in;
  if (!r.completedOk()) {
    std::cerr << "lidar_completion complete: error: " << o.in << ": " << statusName(r.status)
              << ": " << r.message << "\n";
    printJson(j);
    return kInputError;  // every failure of process() is a property of the input
  }
  if (!o.out.empty()) {
    writeCompletion(o.out, r, o);
    j["out"] = o.out;
  }
  j["frame"] = o.canonical ? "canonical" : "input";
  printJson(j);
  return kOk;
}

}  // namespace

Command addCompleteCommand(CLI::App& app) {
  auto o = std::make_shared<CompleteOptions>();
  CLI::App* cmd = app.add_subcommand(
      "complete", "Complete one object's points (or a PCN KITTI-layout folder) without ROS");
  cmd->add_option("--model", o->model, "Model file (.pt or .ts, manifest beside it)")->required();
  cmd->add_option(
         "--in", o->in,
         "PCD, PLY or KITTI .bin of one object (sensor frame), or a folder with cars/ and bboxes/")
      ->required();
  cmd->add_option("--out", o->out,
                  "Completion .pcd/.ply (folder form: output folder, default <in>/completions)");
  cmd->add_option("--box", o->box_file, "Box corners file (8 rows x y z, PCN bboxes/ format)");
  cmd->add_option("--box-center", o->box_center, "Box centre x,y,z (m)")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--box-size", o->box_size, "Box length,width,height (m)")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--box-yaw", o->box_yaw, "Box yaw about z (rad)");
  cmd->add_option("--bank", o->bank,
                  "MMD reference bank folder (complete clouds); no MMD without it");
  cmd->add_flag("--canonical", o->canonical, "Write the completion in the box's canonical frame");
  cmd->add_flag("--smallest-box", o->smallest_box,
                "Without a box: fit the smallest box around the points instead of the "
                "whole-vehicle box (the sensor at the origin of the input's frame)");
  cmd->add_flag("--keep-measured", o->keep_measured,
                "Append the measured points to the completion, marked by a `measured` field (1 "
                "measured, 0 network); Fidelity and MMD stay on the network's points");
  cmd->add_flag("--point-support", o->point_support,
                "Fields seen_distance and mirror_distance per point: metres to the nearest "
                "measured point and to the nearest one mirrored in the box's plane of symmetry");
  cmd->add_option("--threads", o->threads, "Threads (default 2)")->check(CLI::Range(1, 64));
  addSurfaceProjectionOptions(cmd, o->surface_projection);
  return [o]() {
    std::error_code ec;
    if (fs::is_directory(o->in, ec))
      return completeFolder(*o);
    return completeOne(*o);
  };
}

}  // namespace lidar_completion::tools

// lidar_completion meshes / dataset: the car mesh library and simulated training pairs.
#include <iostream>

#include "commands.h"
#include "json_output.h"
#include "library_options.h"
#include "lidar_completion/sim/dataset.h"
#include "progress.h"

namespace lidar_completion::tools {
namespace {

/// Shape augmentation of the training meshes (sim/augmentation.h); off unless
/// --variants-per-mesh is given.
void addAugmentationOptions(CLI::App* cmd, DatasetConfig& d) {
  auto& a = d.augmentation;
  cmd->add_option("--variants-per-mesh", a.variants_per_mesh,
                  "Deformed variants of each training mesh (default 0: off)");
  cmd->add_option("--views-per-variant", d.views_per_variant,
                  "Views of each variant (default: --views-per-mesh)");
  auto range = [&](const char* name, double& lo, double& hi, const char* what) {
    cmd->add_option_function<std::vector<double>>(
           name, [&lo, &hi](const std::vector<double>& v) { lo = v[0], hi = v[1]; }, what)
        ->expected(2);
  };
  range("--aug-length", a.min_length, a.max_length, "Variant length range MIN MAX, m (3.2 5.5)");
  range("--aug-width", a.min_width, a.max_width, "Variant width range MIN MAX, m (1.4 2.1)");
  range("--aug-height", a.min_height, a.max_height, "Variant height range MIN MAX, m (1.2 2.1)");
  cmd->add_option("--aug-max-scale", a.max_scale_change,
                  "Largest relative size change per axis (0.12)");
  cmd->add_option("--aug-max-overhang", a.max_overhang, "Largest bonnet/boot warp (0.2)");
  cmd->add_option("--aug-max-cabin-shift", a.max_cabin_shift, "Largest cabin shift (0.12)");
  cmd->add_option("--aug-max-roof", a.max_roof_change, "Largest roof height change (0.08)");
  cmd->add_option("--aug-max-taper", a.max_taper, "Largest tumblehome change (0.1)");
  cmd->add_option("--aug-splice", a.splice_probability,
                  "Share of variants spliced from the front of one training mesh and the rear "
                  "of another (default 0: off)");
  cmd->add_option("--aug-max-splice-offset", a.max_splice_offset,
                  "Largest distance of the splice cut from the box centre, in half lengths (0.2)");
}

}  // namespace

Command addMeshesCommand(CLI::App& app) {
  struct Options : LibraryOptions {
    bool hidden_share = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "meshes", "Fetch and list the car mesh library (prints its manifest as JSON)");
  addLibraryOptions(cmd, *opt);
  cmd->add_flag("--hidden-share", opt->hidden_share,
                "Add each mesh's hidden_share: the part of its surface no viewpoint outside the "
                "car sees (16,384 samples; sim/visible_surface.h)");
  return [opt]() {
    const MeshLibrary library = loadLibrary(*opt);
    nlohmann::json manifest = nlohmann::json::parse(library.manifestJson());
    if (opt->hidden_share) {
      for (std::size_t i = 0; i < manifest.size(); ++i)  // the manifest lists meshes() in order
        manifest[i]["hidden_share"] = hiddenSurfaceShare(library.meshes()[i].mesh, 16384, 1);
    }
    std::cout << manifest.dump(2) << "\n";
    for (const auto& d : library.duplicates())
      std::cerr << "[meshes] dropped " << d << "\n";
    return kOk;
  };
}

Command addDatasetCommand(CLI::App& app) {
  struct Options : LibraryOptions {
    DatasetConfig dataset;
    std::string calibration =
        std::string(LC_PACKAGE_DIR) + "/config/sensors/hdl64e_s2.1_calibration.json";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("dataset",
                                     "Simulate HDL-64E scans of the library's cars into a PCN-like "
                                     "training set (resumable, deterministic for a seed)");
  addLibraryOptions(cmd, *opt);
  auto& d = opt->dataset;
  cmd->add_option("--out", d.out_dir, "Output folder")->required();
  cmd->add_option("--views-per-mesh", d.views_per_mesh, "Partial views per mesh (default 8)");
  cmd->add_option("--seed", d.seed, "Seed (default 1)");
  cmd->add_option("--complete-points", d.complete_points,
                  "Points of each complete cloud (default 16384)");
  cmd->add_option("--min-points", d.min_partial_points,
                  "Fewest points a view may have (default 10)");
  cmd->add_option("--min-distance", d.min_distance, "Nearest target distance, m (default 4)");
  cmd->add_option("--max-distance", d.max_distance, "Farthest target distance, m (default 40)");
  cmd->add_option("--threads", d.num_threads, "Worker threads (default 1)");
  cmd->add_option("--calibration", opt->calibration,
                  "LiDAR calibration JSON (default: HDL-64E S2.1)");
  cmd->add_option("--dropout", d.lidar.dropout, "Probability that a return is lost (default 0.05)");
  cmd->add_option("--range-noise", d.lidar.range_noise_sigma,
                  "Range noise sigma, m (default 0.02)");
  addAugmentationOptions(cmd, d);
  return [opt]() {
    const std::vector<LaserCalibration> lasers =
        validateAndLoadLasers(opt->dataset, opt->calibration);
    const MeshLibrary library = loadLibrary(*opt);
    ProgressBar bar("dataset");
    const DatasetSummary s =
        buildDataset(library, lasers, opt->dataset,
                     [&](std::size_t done, std::size_t total) { bar.update(done, total); });
    nlohmann::json out{
        {"out", opt->dataset.out_dir},
        {"meshes", library.meshes().size()},
        {"written", s.written},
        {"resumed", s.resumed},
        {"failed", s.failed},
        {"seconds", s.seconds},
        {"views_per_split", s.views_per_split},
        {"views_per_second", s.seconds > 0 ? static_cast<double>(s.written) / s.seconds : 0.0}};
    printJson(out);
    return s.failed > 0 && s.written + s.resumed == 0 ? kFailure : kOk;
  };
}

}  // namespace lidar_completion::tools

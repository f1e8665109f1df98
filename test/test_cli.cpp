// The lidar_completion tool run as a user runs it, on the real scans (test/data/real, and the PCN
// demo car from ../shared/data/real where it is beside the repository).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lidar_completion/core/io.h"
#include "lidar_completion/losses/registry.h"
#include "lidar_completion/sim/kitti.h"
#include "test_util.h"

namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int code;
  std::string out;
};

ToolRun run(const std::string& args) {
  const std::string command = std::string(LC_TOOL) + " " + args + " 2>/tmp/lc_cli_stderr";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe))
    out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string stderrText() {
  std::ifstream in("/tmp/lc_cli_stderr");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string kCar6 = lidar_completion::test::realScan("pcl_car6.pcd");  // shipped

/// The PCN demo car (../shared/data/real, not redistributable) or, where it is absent, a stand-in
/// made from the shipped pcl_car6 scan: every third point of its unit-box form, moved by 2% of
/// its length (so that it differs from unitCar6()).
const std::string& pcn() {
  static const std::string path = [] {
    const std::string demo = lidar_completion::test::realScan("pcn_demo_car.pcd");
    if (!demo.empty())
      return demo;
    const lidar_completion::PointCloud unit =
        lidar_completion::normalizeToUnitBox(lidar_completion::loadPointCloud(kCar6));
    lidar_completion::PointCloud stand_in;
    for (std::size_t i = 0; i < unit.size(); i += 3)
      stand_in.push_back(unit[i] + Eigen::Vector3d(0.02, 0, 0));
    const std::string out = (fs::temp_directory_path() / "lc_cli_pcn_stand_in.pcd").string();
    lidar_completion::savePointCloud(out, stand_in);
    return out;
  }();
  return path;
}

std::size_t pcnPoints() {
  return lidar_completion::loadPointCloud(pcn()).size();
}
const std::string kModel = std::string(LC_SOURCE_DIR) + "/models/online_landau.pt";

fs::path unitCar6() {
  const fs::path out = fs::temp_directory_path() / "lc_cli_car6_unit.pcd";
  const ToolRun r = run("normalize --in " + kCar6 + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << stderrText();
  return out;
}

TEST(Cli, EveryLossOnTheRealScansPrintsFiniteJson) {
  const fs::path gt = unitCar6();
  for (const auto& name : lidar_completion::lossNames()) {
    SCOPED_TRACE(name);
    const ToolRun r = run("loss --pred " + pcn() + " --gt " + gt.string() + " --loss " + name);
    ASSERT_EQ(r.code, 0) << stderrText();
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["loss"], name);
    EXPECT_TRUE(j["params"].is_object());
    EXPECT_TRUE(std::isfinite(j["value"].get<double>()));
    EXPECT_GT(j["value"].get<double>(), 0.0);
    EXPECT_EQ(j["pred_points"], pcnPoints());
    EXPECT_EQ(j["gt_points"], 10031);
  }
}

TEST(Cli, ParametersReductionAndGradientFile) {
  const fs::path gt = unitCar6();
  const fs::path grad = fs::temp_directory_path() / "lc_cli_grad.txt";
  const ToolRun r = run("loss --pred " + pcn() + " --gt " + gt.string() +
                        " --loss weibull --param k=3 --param lambda=2 --reduction sum --grad-out " +
                        grad.string());
  ASSERT_EQ(r.code, 0) << stderrText();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["params"]["k"], 3.0);
  EXPECT_EQ(j["params"]["offset"], "mode");
  EXPECT_EQ(j["reduction"], "sum");
  std::ifstream in(grad);
  std::size_t lines = 0;
  double gx, gy, gz, norm = 0;
  while (in >> gx >> gy >> gz) {
    ++lines;
    EXPECT_TRUE(std::isfinite(gx) && std::isfinite(gy) && std::isfinite(gz));
    norm += gx * gx + gy * gy + gz * gz;
  }
  EXPECT_EQ(lines, pcnPoints());
  EXPECT_GT(norm, 0.0);
}

TEST(Cli, MetricsWithFidelityAndBank) {
  const fs::path gt = unitCar6();
  const fs::path bank = fs::temp_directory_path() / "lc_cli_bank";
  fs::create_directories(bank);
  fs::copy_file(gt, bank / "a.pcd", fs::copy_options::overwrite_existing);
  fs::copy_file(pcn(), bank / "b.pcd", fs::copy_options::overwrite_existing);
  const ToolRun r = run("metrics --pred " + pcn() + " --gt " + gt.string() + " --input " + pcn() +
                        " --bank " + bank.string());
  ASSERT_EQ(r.code, 0) << stderrText();
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"cd_l1", "cd_l2", "f_score", "fidelity", "mmd"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(std::isfinite(j[key].get<double>())) << key;
  }
  EXPECT_EQ(j["fidelity"], 0.0);  // input == prediction
  EXPECT_EQ(j["mmd"], 0.0);       // the prediction itself is in the bank
  EXPECT_EQ(j["mmd_closest"], "b.pcd");
  EXPECT_GT(j["cd_l1"].get<double>(), 0.0);
  EXPECT_LE(j["f_score"].get<double>(), 1.0);
}

// complete: one object in its sensor frame, with a fitted or a given box, and the PCN KITTI folder
// form; the output lies on the object and the JSON says what was done.
TEST(Cli, CompleteOneObjectAndAFolder) {
  const fs::path out = fs::temp_directory_path() / "lc_cli_complete.pcd";
  ToolRun r = run("complete --model " + kModel + " --in " + kCar6 + " --out " + out.string() +
                  " --threads 1");
  ASSERT_EQ(r.code, 0) << stderrText();
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points_in"], 10031);
  EXPECT_EQ(j["points_out"], 2048);
  EXPECT_TRUE(j["mmd"].is_null()) << "no bank: MMD not computed, null";
  const lidar_completion::PointCloud input = lidar_completion::loadPointCloud(kCar6);
  const lidar_completion::PointCloud completion = lidar_completion::loadPointCloud(out.string());
  ASSERT_EQ(completion.size(), 2048u);
  const auto in_box = lidar_completion::boundingBox(input),
             out_box = lidar_completion::boundingBox(completion);
  EXPECT_LT((in_box.center() - out_box.center()).norm(), 1.5)
      << "the completion sits on the object";
  // A given box and the canonical frame: the box's length is 1 there.
  r = run(
      "complete --model " + kModel + " --in " + kCar6 + " --out " + out.string() +
      " --canonical --box-yaw 2.0857 --box-center -37.01,-65.23,-6.21 --box-size 5.66,5.04,1.56");
  ASSERT_EQ(r.code, 0) << stderrText();
  EXPECT_EQ(nlohmann::json::parse(r.out)["frame"], "canonical");
  const auto canonical =
      lidar_completion::boundingBox(lidar_completion::loadPointCloud(out.string()));
  EXPECT_GT(canonical.extent().x(), 0.7);
  EXPECT_LT(canonical.extent().x(), 1.3);
  EXPECT_LT(canonical.center().norm(), 0.3);
  // The surface projection: a radius out of [0, 1] is refused by name; 0 gives the network's
  // own points, which differ from the default's only where the scan is.
  r = run("complete --model " + kModel + " --in " + kCar6 + " --surface-projection 2");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(stderrText().find("--surface-projection"), std::string::npos) << stderrText();
  const fs::path raw_out = fs::temp_directory_path() / "lc_cli_complete_raw.pcd";
  ASSERT_EQ(run("complete --model " + kModel + " --in " + kCar6 + " --out " + raw_out.string() +
                " --canonical --box-yaw 2.0857 --box-center -37.01,-65.23,-6.21 --box-size "
                "5.66,5.04,1.56 --surface-projection 0")
                .code,
            0)
      << stderrText();
  const lidar_completion::PointCloud projected = lidar_completion::loadPointCloud(out.string()),
                                     network = lidar_completion::loadPointCloud(raw_out.string());
  ASSERT_EQ(projected.size(), network.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < network.size(); ++i) {
    const double d = (projected[i] - network[i]).norm();
    moved += d > 1e-6;
    EXPECT_LT(d, 0.05) << "a point moved further than the projection radius";
  }
  EXPECT_GT(moved, 0u);
  EXPECT_LT(moved, network.size()) << "the unseen side stays as the network put it";
  // Kept measured points: the network's 2,048 points, then the input's, marked by `measured`.
  r = run("complete --model " + kModel + " --in " + kCar6 + " --out " + out.string() +
          " --threads 1 --keep-measured");
  ASSERT_EQ(r.code, 0) << stderrText();
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points_out"], 2048);
  EXPECT_EQ(j["points_measured"], 10031);
  EXPECT_EQ(lidar_completion::loadPointCloud(out.string()).size(), 2048u + 10031u);
  std::ifstream kept(out);
  std::string line;
  std::getline(kept, line);
  std::getline(kept, line);
  std::getline(kept, line);
  EXPECT_EQ(line, "FIELDS x y z measured");
  // Point support beside them: two more fields, in metres.
  r = run("complete --model " + kModel + " --in " + kCar6 + " --out " + out.string() +
          " --threads 1 --keep-measured --point-support");
  ASSERT_EQ(r.code, 0) << stderrText();
  std::ifstream supported(out);
  for (int k = 0; k < 3; ++k)
    std::getline(supported, line);
  EXPECT_EQ(line, "FIELDS x y z measured seen_distance mirror_distance");
  EXPECT_EQ(lidar_completion::loadPointCloud(out.string()).size(), 2048u + 10031u);
  // Folder form on a PCN KITTI layout made from a simulated drive.
  const fs::path raw = fs::temp_directory_path() / "lc_cli_complete_raw";
  const fs::path cars = fs::temp_directory_path() / "lc_cli_complete_cars";
  fs::remove_all(raw);
  fs::remove_all(cars);
  ASSERT_EQ(run("simulate-drive --kitti-raw " + (raw / "2011_09_26").string() +
                " --frames 2 --source opencity --split train --split val --split test")
                .code,
            0)
      << stderrText();
  ASSERT_EQ(
      run("kitti-cars --drive " + (raw / "2011_09_26" / "2011_09_26_drive_0001_sync").string() +
          " --out " + cars.string() + " --ground-clearance 0.05")
          .code,
      0)
      << stderrText();
  r = run("complete --model " + kModel + " --in " + cars.string() + " --threads 1");
  ASSERT_EQ(r.code, 0) << stderrText();
  j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["cars"].get<int>(), 0);
  EXPECT_EQ(j["completed"], j["cars"]);
  for (const auto& o : j["objects"])
    EXPECT_TRUE(fs::exists(o["out"].get<std::string>())) << o.dump();
  fs::remove_all(raw);
  fs::remove_all(cars);
}

TEST(Cli, BadFilesAndOptionsExitTwoWithAMessage) {
  const fs::path dir = fs::temp_directory_path();
  std::ofstream(dir / "lc_cli_garbage.pcd") << "garbage";
  struct Case {
    std::string args, fragment;
  };
  const std::vector<Case> cases{
      {"loss --pred /nonexistent.pcd --gt " + pcn() + " --loss cd_l1",
       "/nonexistent.pcd: no such file"},
      {"loss --pred " + (dir / "lc_cli_garbage.pcd").string() + " --gt " + pcn() + " --loss cd_l1",
       "lc_cli_garbage.pcd"},
      {"loss --pred " + pcn() + " --gt " + pcn() + " --loss nope", "valid: cd_l1"},
      {"loss --pred " + pcn() + " --gt " + pcn() + " --loss landau --param sigma=1",
       "valid: offset"},
      {"loss --pred " + pcn() + " --gt " + pcn() + " --loss cd_l1 --reduction median", "mean, sum"},
      {"metrics --pred " + pcn() + " --gt " + pcn() + " --bank /nonexistent_dir", "does not exist"},
      {"metrics --pred " + pcn() + " --gt " + pcn() + " --tau -1", "--tau"},
      {"distill --histogram /nonexistent.csv", "cannot open"},
      {"distill --method guess", "valid: exact"},
      {"loss --pred " + pcn(), "required"},
      {"meshes --source nowhere", "valid: flightgear, torcs, opencity"},
      {"dataset --out /tmp/lc_cli_ds --views-per-mesh 0 --source opencity", "views_per_mesh"},
      {"simulate-drive --out /tmp/lc_cli.bag --source opencity --frames 0", "frames"},
      {"track-eval --model " + kModel + " --source opencity --voxel 0", "voxel_size"},
      {"track-eval --model " + kModel + " --source opencity --window -1", "window_s"},
      {"track-eval --model " + kModel + " --source opencity --max-accumulated 0", "max_points"},
      {"track-eval --model " + kModel + " --source opencity --max-heading-change 0",
       "max_heading_change_deg"},
      {"track-eval --model " + kModel + " --source opencity --box-flip-probability 2",
       "--box-flip-probability must be in [0, 1]"},
      {"track-eval --model /nonexistent.yaml --source opencity --frames 1", "/nonexistent"},
      {"track-eval --model " + kModel +
           " --source opencity --boxes clusters --box-jitter-center 0.1",
       "--boxes clusters takes the segmenter's boxes"},
      {"track-eval --model " + kModel +
           " --source opencity --boxes clusters "
           "--tracker-position-gain 0",
       "position_gain"},
      {"track-eval --model " + kModel + " --source opencity --max-parked-speed -1",
       "max_parked_speed_mps"},
      {"track-eval --model " + kModel + " --source opencity --odometry-scale-error 0.02",
       "give --fixed-frame"},
      {"track-eval --model " + kModel + " --source opencity --fixed-frame --odometry-yaw-drift 20",
       "yaw_drift_deg_s"},
      {"track-eval --model " + kModel +
           " --source opencity --fixed-frame --odometry-position-jitter -0.1",
       "position_jitter_m must be finite and within [0, 5], got -0.1"},
      {"track-eval --model " + kModel + " --source opencity --odometry-yaw-jitter 0.1",
       "give --fixed-frame"},
      {"kitti2bag --drive /nonexistent_drive --out /tmp/lc_cli.bag", "no such drive folder"},
      {"kitti-cars --drive /tmp --out /tmp/lc_cli_cars", "velodyne_points"},
      {"kitti-cars --drive /tmp --out /tmp/lc_cli_cars --ground-clearance -0.1",
       "ground_clearance must be finite and >= 0"},
      {"dataset --out /tmp/lc_cli_ds --source opencity --variants-per-mesh 2 --aug-max-overhang "
       "0.5",
       "max_overhang"},
      {"dataset --out /tmp/lc_cli_ds --source opencity --variants-per-mesh 2 --aug-length 6 5",
       "min_length"},
      {"complete --model " + kModel + " --in /nonexistent.pcd", "/nonexistent.pcd"},
      {"complete --model " + kModel + " --in " + (dir / "lc_cli_garbage.pcd").string(),
       "lc_cli_garbage.pcd"},
      {"complete --model " + kModel + " --in " + kCar6 + " --box-center 1,2,3", "--box-size"},
      {"complete --model " + kModel + " --in " + kCar6 + " --box-center 1,2,3 --box-size 4,0,1.5",
       "positive"},
      {"complete --model " + kModel + " --in " + kCar6 + " --box-center nan,2,3 --box-size 4,2,1.5",
       "finite"},
      {"complete --model /nonexistent.pt --in " + kCar6, "no such model file"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const ToolRun r = run(c.args);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(stderrText().find(c.fragment), std::string::npos) << stderrText();
  }
}

TEST(Cli, DatasetAndSimulateDriveOnTheSmallMeshPackage) {
  const fs::path ds = fs::temp_directory_path() / "lc_cli_dataset";
  fs::remove_all(ds);
  const ToolRun r = run("dataset --out " + ds.string() +
                        " --source opencity --views-per-mesh 2 --complete-points 512");
  ASSERT_EQ(r.code, 0) << stderrText();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["meshes"], 4);
  EXPECT_EQ(j["written"].get<int>() + j["failed"].get<int>(), 8);
  EXPECT_TRUE(fs::exists(ds / "index.json"));
  EXPECT_TRUE(fs::exists(ds / "test" / "visible_complete" / "oc_renault8.pcd"));
  fs::remove_all(ds);
  // The manifest with each mesh's hidden share: opencity's toy cars are closed shells.
  const ToolRun m = run("meshes --source opencity --hidden-share");
  ASSERT_EQ(m.code, 0) << stderrText();
  const auto manifest = nlohmann::json::parse(m.out);
  ASSERT_EQ(manifest.size(), 4u);
  for (const auto& mesh : manifest) {
    EXPECT_GE(mesh["hidden_share"].get<double>(), 0.0) << mesh["id"];
    EXPECT_LT(mesh["hidden_share"].get<double>(), 0.05) << mesh["id"];
  }
  const fs::path bag = fs::temp_directory_path() / "lc_cli_drive.bag";
  const ToolRun d =
      run("simulate-drive --out " + bag.string() + " --source opencity --split train --frames 3");
  ASSERT_EQ(d.code, 0) << stderrText();
  EXPECT_EQ(nlohmann::json::parse(d.out)["frames"], 3);
  EXPECT_GT(fs::file_size(bag), 100000u);
  fs::remove(bag);
}

// kitti2bag on a drive in KITTI's raw layout: world -> base_link from its OXTS packets; a corrupt
// packet stops it with the file's name and the way round it.
TEST(Cli, Kitti2BagReadsTheOxtsPoses) {
  const fs::path raw = fs::temp_directory_path() / "lc_cli_kitti2bag_raw";
  const fs::path bag = fs::temp_directory_path() / "lc_cli_kitti2bag.bag";
  fs::remove_all(raw);
  ASSERT_EQ(run("simulate-drive --kitti-raw " + (raw / "2011_09_26").string() +
                " --frames 2 --source opencity --split train")
                .code,
            0)
      << stderrText();
  const fs::path drive = raw / "2011_09_26" / "2011_09_26_drive_0001_sync";
  ToolRun r = run("kitti2bag --drive " + drive.string() + " --out " + bag.string());
  ASSERT_EQ(r.code, 0) << stderrText();
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["world_to_base_link"], "oxts (2 poses)");
  EXPECT_NEAR(j["oxts_position_accuracy_m"]["median"].get<double>(), 0.02, 1e-12);
  EXPECT_EQ(stderrText().find("warning"), std::string::npos) << stderrText();
  // Fixes without RTK (0.5 m): converted, with a warning about parked cars' memories.
  for (const char* name : {"0000000000.txt", "0000000001.txt"}) {
    const fs::path packet = drive / "oxts" / "data" / name;
    std::ifstream in(packet);
    std::vector<std::string> fields{std::istream_iterator<std::string>(in), {}};
    ASSERT_EQ(fields.size(), 30u);
    fields[6 + lidar_completion::kPosAccuracy] = "0.5";
    std::ofstream out(packet);
    for (const auto& f : fields)
      out << f << ' ';
  }
  r = run("kitti2bag --drive " + drive.string() + " --out " + bag.string());
  ASSERT_EQ(r.code, 0) << stderrText();
  EXPECT_NE(stderrText().find("median position accuracy is 0.500 m"), std::string::npos)
      << stderrText();
  std::ofstream(drive / "oxts" / "data" / "0000000001.txt") << "49.011 8.4229\n";
  r = run("kitti2bag --drive " + drive.string() + " --out " + bag.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(stderrText().find("0000000001.txt:1: an OXTS packet needs 30 numbers"),
            std::string::npos)
      << stderrText();
  EXPECT_NE(stderrText().find("--no-oxts"), std::string::npos) << stderrText();
  r = run("kitti2bag --drive " + drive.string() + " --out " + bag.string() + " --no-oxts");
  ASSERT_EQ(r.code, 0) << stderrText();
  EXPECT_EQ(nlohmann::json::parse(r.out)["world_to_base_link"], "none (--no-oxts)");
  fs::remove_all(raw);
  fs::remove(bag);
}

/// A CSV line's fields (a trailing empty field is not returned).
std::vector<std::string> csvFields(const std::string& line) {
  std::stringstream fields(line);
  std::vector<std::string> f;
  for (std::string v; std::getline(fields, v, ',');)
    f.push_back(v);
  return f;
}

// track-eval on a short drive past the small package's cars: every tracked car completed from
// its sweep and from its track's sweeps, equal on a track's first sweep, with more points later.
TEST(Cli, TrackEvalCompletesEachTrackBothWays) {
  const fs::path records = fs::temp_directory_path() / "lc_cli_tracks.csv";
  const ToolRun r = run("track-eval --model " + kModel +
                        " --source opencity --split train --split val --split test --frames 4 "
                        "--records " +
                        records.string());
  ASSERT_EQ(r.code, 0) << stderrText();
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GT(j["all"]["completions"].get<int>(), 0);
  EXPECT_EQ(j["by_track_sweeps"][0]["cd_l1_x1e3_single"],
            j["by_track_sweeps"][0]["cd_l1_x1e3_accumulated"]);
  std::ifstream in(records);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("frame,track_id,mesh,distance,track_sweeps,points,points_accumulated", 0),
            0u)
      << line;
  std::size_t rows = 0, later_with_more = 0;
  while (std::getline(in, line)) {
    ++rows;
    const std::vector<std::string> f = csvFields(line);
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), 23) << line;
    EXPECT_EQ(f[14], "-1") << "the true boxes' path has no tracker id: " << line;
    for (std::size_t k = 19; k < 24; ++k)  // box_*: the pipeline was given the true box
      EXPECT_EQ(std::stod(f[k]), 0.0) << "column " << k << ": " << line;
    if (std::stoi(f[4]) == 1)
      EXPECT_EQ(f[6], "0") << "a track's first sweep has nothing accumulated: " << line;
    else
      later_with_more += std::stoi(f[6]) > 0;
  }
  EXPECT_EQ(rows, j["all"]["completions"].get<std::size_t>());
  EXPECT_GT(later_with_more, 0u);
  fs::remove(records);
}

// The cluster path: the segmenter's vehicles tracked in the drive's world frame, parked tracks
// accumulated there and their boxes refitted; every record has a tracker id, the sweep alone
// from the tracker's box, and its box error against the true car. The refit needs the frame.
TEST(Cli, TrackEvalFollowsTheClusterPath) {
  const fs::path records = fs::temp_directory_path() / "lc_cli_cluster_tracks.csv";
  const std::string cluster_path = "track-eval --model " + kModel +
                                   " --source opencity --split train --split val --split test "
                                   "--frames 6 --boxes clusters --clutter --parked-only "
                                   "--refit-parked-box ";
  const ToolRun no_frame = run(cluster_path);
  EXPECT_EQ(no_frame.code, 2);
  EXPECT_NE(stderrText().find("--refit-parked-box refits parked tracks' boxes: give --fixed-frame"),
            std::string::npos)
      << stderrText();
  const ToolRun r =
      run(cluster_path + "--tracking-world-frame --fixed-frame --records " + records.string());
  ASSERT_EQ(r.code, 0) << stderrText();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["boxes"], "clusters");
  ASSERT_GT(j["all"]["completions"].get<int>(), 0);
  EXPECT_TRUE(j["all"].contains("cd_l1_x1e3_tracked_box_single"));
  std::ifstream in(records);
  std::string line;
  std::getline(in, line);
  std::size_t rows = 0, accumulated = 0, refitted = 0, box_off = 0;
  while (std::getline(in, line)) {
    ++rows;
    const std::vector<std::string> f = csvFields(line);
    ASSERT_EQ(f.size(), 24u) << line;
    EXPECT_GE(std::stoi(f[14]), 0) << line;
    EXPECT_GT(std::stod(f[15]), 0) << line;
    accumulated += std::stoi(f[6]) > 0;
    if (f[18] == "1") {
      EXPECT_EQ(f[17], "1") << "only parked tracks are refitted: " << line;
    }
    refitted += f[18] == "1";
    box_off += std::stod(f[19]) + std::stod(f[20]) > 0;  // a cluster box is never exact
  }
  EXPECT_EQ(rows, j["all"]["completions"].get<std::size_t>());
  EXPECT_GT(accumulated, 0u) << "no parked car was accumulated";
  EXPECT_GT(refitted, 0u) << "no parked box was refitted";
  EXPECT_EQ(j["boxes_refitted"].get<std::size_t>(), refitted);
  EXPECT_EQ(box_off, rows);
  fs::remove(records);
}

// The same path with the world frame replaced by a drifting wheel odometry's (2% of distance,
// half a degree per second, a localiser's jitter on top): it runs, says so, and still remembers
// parked cars in it.
TEST(Cli, TrackEvalTakesADriftingOdometry) {
  const fs::path records = fs::temp_directory_path() / "lc_cli_odometry_tracks.csv";
  const ToolRun r = run("track-eval --model " + kModel +
                        " --source opencity --split train --split val --split test --frames 6 "
                        "--boxes clusters --clutter --tracking-world-frame --fixed-frame "
                        "--parked-only --odometry-scale-error 0.02 --odometry-yaw-drift 0.5 "
                        "--odometry-position-jitter 0.02 --odometry-yaw-jitter 0.1 --records " +
                        records.string());
  ASSERT_EQ(r.code, 0) << stderrText();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["odometry_scale_error"].get<double>(), 0.02);
  EXPECT_EQ(j["odometry_yaw_drift_deg_s"].get<double>(), 0.5);
  EXPECT_EQ(j["odometry_position_jitter_m"].get<double>(), 0.02);
  EXPECT_EQ(j["odometry_yaw_jitter_deg"].get<double>(), 0.1);
  ASSERT_GT(j["all"]["completions"].get<int>(), 0);
  std::ifstream in(records);
  std::string line;
  std::getline(in, line);
  std::size_t accumulated = 0;
  while (std::getline(in, line))
    accumulated += std::stoi(csvFields(line)[6]) > 0;
  EXPECT_GT(accumulated, 0u) << "no parked car was accumulated in the drifting frame";
  fs::remove(records);
}

TEST(Cli, DistillWritesRankingYamlAndPlot) {
  const fs::path dir = fs::temp_directory_path();
  const fs::path hist = dir / "lc_cli_hist.csv";
  std::ofstream(hist) << "d,p\n0,0.1\n0.002,0.5\n0.006,0.3\n0.01,0.1\n";
  const fs::path yaml = dir / "lc_cli_distill.yaml", png = dir / "lc_cli_distill.png";
  fs::remove(png);
  const ToolRun r = run("distill --histogram " + hist.string() + " --out " + yaml.string() +
                        " --plot " + png.string());
  ASSERT_EQ(r.code, 0) << stderrText();
  EXPECT_NE(r.out.find("landau"), std::string::npos);
  const auto spec = lidar_completion::lossSpecFromYaml(YAML::LoadFile(yaml.string())["loss"]);
  EXPECT_NO_THROW(lidar_completion::makeLoss(spec));
  ASSERT_TRUE(fs::exists(png));
  std::ifstream in(png, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

}  // namespace

// Data-parallel training on c10d/Gloo over loopback: the real `lidar_completion train` processes,
// two ranks against one, a rank that never joins, a rank that dies, configs that differ, resume.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "lidar_completion/model/network_io.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

const fs::path& workDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("lc_dist_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    const std::string command = std::string(LC_TOOL) + " dataset --out " + (d / "data").string() +
                                " --source opencity --views-per-mesh 6 --complete-points 1024" +
                                " --threads 2 >/dev/null 2>&1";
    if (std::system(command.c_str()) != 0)
      throw std::runtime_error("cannot build the test data set: " + command);
    return d;
  }();
  return dir;
}

/// A small seeded-network config writing to out_dir `name`.
std::string writeConfig(const std::string& name, int steps = 20, int seed = 4) {
  const fs::path path = workDir() / (name + ".yaml");
  std::ofstream(path) << "dataset: " << (workDir() / "data").string() << "\n"
                      << "out_dir: " << (workDir() / name).string() << "\n"
                      << "network: {architecture: seeded, encoder1_hidden: 16, encoder1_out: 32,"
                      << " encoder2_hidden: 32, global_features: 64, coarse_points: 32,"
                      << " coarse_hidden: 64, grid_size: 2, fold_hidden: 32, input_seeds: 8}\n"
                      << "loss: {name: landau}\nbatch_size: 16\nsteps: " << steps
                      << "\nlearning_rate: 3.0e-3\ngt_points: 512\nval_every: 1000\n"
                      << "val_samples: 4\ncheckpoint_every: 10\nnum_threads: 1\nseed: " << seed
                      << "\n";
  return path.string();
}

struct Rank {
  pid_t pid = -1;
  fs::path err;
};

/// Starts `lidar_completion train ARGS` as its own process (stdout and stderr to files).
Rank start(const std::string& args, const std::string& tag) {
  Rank r;
  r.err = workDir() / (tag + ".err");
  const std::string command = "exec " + std::string(LC_TOOL) + " train " + args + " >" +
                              (workDir() / (tag + ".out")).string() + " 2>" + r.err.string();
  r.pid = fork();
  if (r.pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return r;
}

/// Exit code of a rank, or -1 when it did not end within `seconds` (then it is killed).
int finish(const Rank& r, double seconds = 120) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (waitpid(r.pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(r.pid, SIGKILL);
      waitpid(r.pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string distFlags(int world, int rank, int port, const std::string& extra = "") {
  return " --world-size " + std::to_string(world) + " --rank " + std::to_string(rank) +
         " --master-addr 127.0.0.1 --master-port " + std::to_string(port) + " " + extra;
}

/// Runs `world` ranks of `config` to the end; returns their exit codes.
std::vector<int> runRanks(const std::string& config, int world, int port,
                          const std::string& extra = "") {
  std::vector<Rank> ranks;
  for (int r = 0; r < world; ++r) {
    ranks.push_back(start("--config " + config + distFlags(world, r, port, extra),
                          fs::path(config).stem().string() + "_r" + std::to_string(r)));
  }
  std::vector<int> codes;
  for (const Rank& r : ranks)
    codes.push_back(finish(r));
  return codes;
}

std::vector<std::vector<double>> logRows(const std::string& name) {
  std::ifstream in(workDir() / name / "log.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');)
      row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

/// Parameter distance between two trained models: ||a - b|| / ||a|| over all parameters, and
/// the largest absolute difference.
std::pair<double, double> parameterDistance(const std::string& a, const std::string& b) {
  ModelManifest ma, mb;
  CompletionNet na = loadNetwork((workDir() / a / "model.pt").string(), ma);
  CompletionNet nb = loadNetwork((workDir() / b / "model.pt").string(), mb);
  const auto pa = na->parameters(), pb = nb->parameters();
  double diff = 0, norm = 0, worst = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    diff += (pa[i] - pb[i]).pow(2).sum().item<double>();
    norm += pa[i].pow(2).sum().item<double>();
    worst = std::max(worst, (pa[i] - pb[i]).abs().max().item<double>());
  }
  return {std::sqrt(diff / norm), worst};
}

// Two ranks of 8 = one process of 16: the same losses (to the all-reduce's summation order) and
// parameters; rank 0 alone writes, the manifest records the world and the global batch.
TEST(Distributed, TwoRanksTrainAsOneProcessWithTheGlobalBatch) {
  const std::string one = writeConfig("one"), two = writeConfig("two");
  ASSERT_EQ(
      std::system((std::string(LC_TOOL) + " train --config " + one + " >/dev/null 2>&1").c_str()),
      0);
  const std::vector<int> codes = runRanks(two, 2, 29731);
  ASSERT_EQ(codes, (std::vector<int>{0, 0})) << readText(workDir() / "two_r1.err");
  const auto a = logRows("one"), b = logRows("two");
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), 20u);
  // The same batches and the same arithmetic up to the summation order of the all-reduce: the
  // first steps agree to float precision; later the order's last-bit differences grow, as any
  // change of summation order does in training (Adam turns near-zero gradients' noise into steps
  // of up to the learning rate), so the later steps and the parameters agree more loosely.
  for (std::size_t s = 0; s < a.size(); ++s)
    EXPECT_NEAR(a[s][1], b[s][1], (s < 5 ? 1e-6 : 5e-3) * a[s][1]) << "step " << s + 1;
  EXPECT_EQ(b[0].size(), 14u) << "log.csv has the all-reduce column";
  EXPECT_GT(b[5][13], 0.0) << "the all-reduce is timed";
  const auto [relative, worst] = parameterDistance("one", "two");
  EXPECT_LT(relative, 1e-2) << "largest difference " << worst;
  const ModelManifest m = ModelManifest::load((workDir() / "two" / "model.yaml").string());
  EXPECT_EQ(m.world_size, 2);
  EXPECT_EQ(m.batch_size, 16);
}

// Interrupted after 10 steps and resumed by both ranks = the uninterrupted run, exactly.
TEST(Distributed, BothRanksResumeFromRankZerosCheckpoint) {
  const std::string whole = writeConfig("whole"), parts = writeConfig("parts");
  ASSERT_EQ(runRanks(whole, 2, 29741), (std::vector<int>{0, 0}));
  ASSERT_EQ(runRanks(parts, 2, 29742, "--stop-after 10"), (std::vector<int>{0, 0}));
  EXPECT_FALSE(fs::exists(workDir() / "parts" / "model.pt"));
  ASSERT_EQ(runRanks(parts, 2, 29743, "--resume"), (std::vector<int>{0, 0}))
      << readText(workDir() / "parts_r1.err");
  EXPECT_EQ(parameterDistance("whole", "parts").second, 0.0);
}

// Faults end every rank with a non-zero exit and a message naming the rank, within the timeout.
TEST(Distributed, AMissingDeadOrDifferentRankIsNamedAndNothingHangs) {
  const std::string config = writeConfig("fault", 400);
  // Rank 1 never comes.
  auto t0 = std::chrono::steady_clock::now();
  Rank alone = start("--config " + config + distFlags(2, 0, 29751, "--dist-timeout 3"), "alone");
  EXPECT_NE(finish(alone, 60), 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  EXPECT_NE(readText(alone.err).find("rank(s) 1 did not join"), std::string::npos)
      << readText(alone.err);
  // Rank 1 pointed at a port where no rank 0 serves the store.
  t0 = std::chrono::steady_clock::now();
  Rank lost = start("--config " + config + distFlags(2, 1, 29759, "--dist-timeout 3"), "lost");
  EXPECT_NE(finish(lost, 60), 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  EXPECT_NE(readText(lost.err).find("cannot reach rank 0's rendezvous store at 127.0.0.1:29759"),
            std::string::npos)
      << readText(lost.err);
  // Rank 1 dies in the middle of the run.
  Rank r0 = start("--config " + config + distFlags(2, 0, 29752, "--dist-timeout 10"), "live0");
  Rank r1 = start("--config " + config + distFlags(2, 1, 29752, "--dist-timeout 10"), "live1");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (logRows("fault").size() < 5 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(r1.pid, SIGKILL);  // the rank itself (the shell exec'd it)
  finish(r1, 10);
  t0 = std::chrono::steady_clock::now();
  EXPECT_NE(finish(r0, 60), 0) << "rank 0 must fail, not hang";
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  const std::string died = readText(r0.err);
  EXPECT_NE(died.find("rank 1 stopped first"), std::string::npos) << died;
  // Ranks with different configurations are refused at start.
  const std::string other = writeConfig("other", 400, 5);
  Rank c0 = start("--config " + config + distFlags(2, 0, 29753, "--dist-timeout 10"), "cfg0");
  Rank c1 = start("--config " + other + distFlags(2, 1, 29753, "--dist-timeout 10"), "cfg1");
  EXPECT_NE(finish(c0, 60), 0);
  EXPECT_NE(finish(c1, 60), 0);
  EXPECT_NE(readText(c0.err).find("configuration differs"), std::string::npos) << readText(c0.err);
  EXPECT_NE(readText(c1.err).find("configuration differs"), std::string::npos) << readText(c1.err);
  // Bad flags exit 2 with the reason.
  Rank bad = start("--config " + config + " --world-size 2 --rank 2", "badflags");
  EXPECT_EQ(finish(bad, 30), 2);
  EXPECT_NE(readText(bad.err).find("rank must be in [0, 1]"), std::string::npos)
      << readText(bad.err);
}

}  // namespace
}  // namespace lidar_completion

// Metrics on hand-made cases and against brute force; PCD/PLY reading, writing and bad files.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "lidar_completion/core/io.h"
#include "lidar_completion/core/metrics.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;
using test::randomCloud;
using test::realScan;
using test::testSeed;

fs::path tempDir() {
  const fs::path dir = fs::temp_directory_path() / ("lc_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(Metrics, HandComputedChamferAndFScore) {
  const PointCloud pred{{0, 0, 0}}, gt{{1, 0, 0}, {0, 2, 0}};
  const ChamferMetrics m = chamferMetrics(pred, gt, 1.5);
  EXPECT_DOUBLE_EQ(m.cd_l1, 0.5 * (1.0 + 1.5));
  EXPECT_DOUBLE_EQ(m.cd_l2, 1.0 + 2.5);
  EXPECT_DOUBLE_EQ(m.precision, 1.0);
  EXPECT_DOUBLE_EQ(m.recall, 0.5);
  EXPECT_NEAR(m.f_score, 2.0 / 3.0, 1e-15);
  const ChamferMetrics none = chamferMetrics(pred, gt, 0.5);
  EXPECT_EQ(none.f_score, 0.0);
}

TEST(Metrics, IdenticalCloudsAreZeroAndPerfect) {
  std::mt19937 rng(testSeed(3));
  const PointCloud c = randomCloud(rng, 500);
  const ChamferMetrics m = chamferMetrics(c, c);
  EXPECT_EQ(m.cd_l1, 0.0);
  EXPECT_EQ(m.cd_l2, 0.0);
  EXPECT_EQ(m.f_score, 1.0);
  EXPECT_EQ(fidelity(c, c), 0.0);
}

TEST(Metrics, FidelityIsOneSidedMeanSquaredDistance) {
  const PointCloud input{{0, 0, 0}, {3, 0, 0}}, output{{1, 0, 0}};
  EXPECT_DOUBLE_EQ(fidelity(input, output), (1.0 + 4.0) / 2.0);
  // Extra output points far from the input do not change Fidelity.
  const PointCloud more{{1, 0, 0}, {100, 100, 100}};
  EXPECT_DOUBLE_EQ(fidelity(input, more), 2.5);
}

TEST(Metrics, BadInputIsAClearError) {
  const PointCloud ok{{0, 0, 0}}, empty, nan{{0, std::nan(""), 0}};
  EXPECT_THROW(chamferMetrics(ok, empty), InvalidInput);
  EXPECT_THROW(chamferMetrics(nan, ok), InvalidInput);
  EXPECT_THROW(fidelity(ok, nan), InvalidInput);
  EXPECT_THROW(chamferMetrics(ok, ok, 0.0), InvalidInput);
}

/// n points on the surface of a box of the given size centred at the origin: car-like bank
/// clouds that differ only a little, the hard case for pruning.
PointCloud boxSurface(std::mt19937& rng, std::size_t n, const Eigen::Vector3d& size) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::uniform_int_distribution<int> face(0, 5);
  PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const int f = face(rng);
    p[f / 2] = f % 2 ? 0.5 : -0.5;
    cloud.push_back(p.cwiseProduct(size));
  }
  return cloud;
}

/// n points on the surface of a car-like box: length 1, width 0.42 and height 0.33, each +-0.08.
PointCloud carLikeSurface(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> jitter(-0.08, 0.08);
  const Eigen::Vector3d size(1.0, 0.42 + jitter(rng), 0.33 + jitter(rng));
  return boxSurface(rng, n, size);
}

/// within(threshold) against the brute-force minimum `best`: below it (no), at it and above (yes,
/// with a cloud that really is within), on one and on several search threads.
void expectGateAnswersLikeBruteForce(const ReferenceBank& bank, const ReferenceBank& threaded,
                                     const PointCloud& completion,
                                     const std::vector<PointCloud>& clouds, double best) {
  for (const double t : {best * 0.5, best * (1 - 1e-6), best, best * (1 + 1e-6), best * 2}) {
    SCOPED_TRACE("threshold " + std::to_string(t / best) + " x the minimum");
    for (const ReferenceBank* b : {&bank, &threaded}) {
      ReferenceBank::Match match{-1, clouds.size()};
      const bool yes = b->within(completion, t, &match);
      EXPECT_EQ(yes, best <= t);
      if (!yes) {
        EXPECT_EQ(match.index, clouds.size()) << "match untouched on a no";
        continue;
      }
      ASSERT_LT(match.index, clouds.size());
      EXPECT_LE(match.cd_l2, t * (1 + 1e-12));
      const double exact = chamferMetrics(completion, clouds[match.index]).cd_l2;
      EXPECT_LE(exact, t * (1 + 1e-12)) << "the cloud given is within the threshold";
      EXPECT_LE(exact, match.cd_l2 * (1 + 1e-12)) << "match.cd_l2 bounds its CD-L2 from above";
    }
  }
}

// The gate's quick upper bound: at a threshold well above the minimum (the node's case: max_mmd
// 0.01 against a typical MMD of 0.001) within() answers from it, with no pruned search, and the
// bound it returns is a true upper bound of that cloud's CD-L2.
TEST(ReferenceBankTest, QuickUpperBoundAnswersLooseThresholdsAndBoundsFromAbove) {
  const auto seed = testSeed(23);
  LC_SEED_TRACE(seed);
  std::mt19937 rng(seed);
  std::vector<PointCloud> bank_clouds;
  for (int i = 0; i < 12; ++i)
    bank_clouds.push_back(carLikeSurface(rng, 4000));
  ReferenceBankConfig config;
  config.distance_field_nodes = 1 << 16;
  const ReferenceBank bank(bank_clouds, {}, config);
  for (int trial = 0; trial < 4; ++trial) {
    const PointCloud completion = carLikeSurface(rng, 2048);
    const double best = bank.closest(completion, BankSearch::brute_force).cd_l2;
    ReferenceBank::SearchStats stats;
    ReferenceBank::Match match{-1, bank.size()};
    ASSERT_TRUE(bank.within(completion, 10 * best, &match, &stats));
    EXPECT_GE(stats.quick_bounds, 1u);
    EXPECT_EQ(stats.second_bounds, 0u) << "answered by the quick bound, no pruned search";
    EXPECT_EQ(stats.exact_started, 0u);
    ASSERT_LT(match.index, bank.size());
    const double exact = chamferMetrics(completion, bank_clouds[match.index]).cd_l2;
    EXPECT_LE(exact, match.cd_l2) << "the quick bound is an upper bound";
    EXPECT_LE(match.cd_l2, 10 * best);
    // Below the minimum the quick bound cannot say yes; the pruned search says no.
    EXPECT_FALSE(bank.within(completion, best * 0.999, nullptr, &stats));
    EXPECT_GT(stats.second_bounds + stats.field_queries, 0u);
  }
}

TEST(ReferenceBankTest, EverySearchFindsTheBruteForceMinimum) {
  const auto seed = testSeed(21);
  LC_SEED_TRACE(seed);
  std::mt19937 rng(seed);
  std::vector<PointCloud> bank_clouds;
  for (int i = 0; i < 30; ++i)
    bank_clouds.push_back(carLikeSurface(rng, 1500 + 37 * i));
  bank_clouds.push_back(bank_clouds[4]);  // an exact duplicate: ties go to the lower index
  ReferenceBankConfig config;
  config.distance_field_nodes = 20000;
  config.num_threads = 2;
  const ReferenceBank bank(bank_clouds, {}, config);
  config.search_threads = 3;  // the worker pool's path: more threads than this machine's cores
  const ReferenceBank threaded_bank(bank_clouds, {}, config);
  std::vector<PointCloud> completions;
  for (int trial = 0; trial < 6; ++trial) {
    completions.push_back(carLikeSurface(rng, 512));
  }
  completions.push_back(bank_clouds[4]);  // distance 0 to two bank clouds
  PointCloud large = bank_clouds[2];      // mostly outside the grid: bounds loosen, stay exact
  for (auto& p : large)
    p *= 2.5;
  completions.push_back(large);
  completions.push_back({{0.1, 0.0, 0.0}});  // a single point
  std::size_t pruned_queries = 0, brute_queries = 0;
  for (std::size_t c = 0; c < completions.size(); ++c) {
    SCOPED_TRACE("completion " + std::to_string(c));
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_index = 0;
    for (std::size_t i = 0; i < bank_clouds.size(); ++i) {
      const double v = chamferMetrics(completions[c], bank_clouds[i]).cd_l2;
      if (v < best) {
        best = v;
        best_index = i;
      }
    }
    ReferenceBank::SearchStats pruned_stats, brute_stats;
    const auto pruned = bank.closest(completions[c], BankSearch::pruned, &pruned_stats);
    const auto early = bank.closest(completions[c], BankSearch::early_exit);
    const auto brute = bank.closest(completions[c], BankSearch::brute_force, &brute_stats);
    const auto threaded = threaded_bank.closest(completions[c]);
    for (const auto& match : {pruned, early, brute, threaded}) {
      EXPECT_EQ(match.index, best_index);
      EXPECT_NEAR(match.cd_l2, best, 1e-12 * best + 1e-300);
    }
    EXPECT_GE(pruned_stats.exact_completed, 1u);
    pruned_queries += pruned_stats.exact_queries + pruned_stats.field_queries;
    expectGateAnswersLikeBruteForce(bank, threaded_bank, completions[c], bank_clouds, best);
    brute_queries += brute_stats.exact_queries;
  }
  EXPECT_EQ(bank.closest(completions[6]).index, 4u);
  // Two callers at once on one bank (the second gets its own scratch buffers): same answers.
  std::vector<ReferenceBank::Match> alone, together(completions.size());
  for (const auto& completion : completions)
    alone.push_back(threaded_bank.closest(completion));
  std::thread other([&] {
    for (std::size_t c = 0; c < completions.size(); c += 2)
      together[c] = threaded_bank.closest(completions[c]);
  });
  for (std::size_t c = 1; c < completions.size(); c += 2)
    together[c] = threaded_bank.closest(completions[c]);
  other.join();
  for (std::size_t c = 0; c < completions.size(); ++c) {
    EXPECT_EQ(together[c].index, alone[c].index);
    EXPECT_EQ(together[c].cd_l2, alone[c].cd_l2);
  }
  // The bounds must do real work: far fewer queries than summing every bank cloud.
  EXPECT_LT(pruned_queries * 4, brute_queries);
  const std::vector<PointCloud> two{bank_clouds[3], bank_clouds[7]};
  EXPECT_NEAR(minimumMatchingDistance(two, bank), 0.0, 1e-15);
}

TEST(ReferenceBankTest, BadBanksAndSettingsAreClearErrors) {
  EXPECT_THROW(ReferenceBank({}), InvalidInput);
  const PointCloud ok{{0, 0, 0}, {1, 0, 0}}, nan{{0, std::nan(""), 0}};
  EXPECT_THROW(ReferenceBank({ok, PointCloud{}}), InvalidInput);
  EXPECT_THROW(ReferenceBank({ok, nan}), InvalidInput);
  EXPECT_THROW(ReferenceBank({ok}, {"a", "b"}), InvalidInput);
  ReferenceBankConfig config;
  config.completion_cell_factor = 0;
  EXPECT_THROW(ReferenceBank({ok}, {}, config), InvalidInput);
  const ReferenceBank bank({ok});
  EXPECT_THROW(bank.closest(PointCloud{}), InvalidInput);
  EXPECT_THROW(bank.closest(nan), InvalidInput);
  EXPECT_THROW(bank.within(ok, -1.0), InvalidInput);
  EXPECT_THROW(bank.within(ok, std::nan("")), InvalidInput);
  EXPECT_THROW(bank.within(ok, std::numeric_limits<double>::infinity()), InvalidInput);
  EXPECT_THROW(bank.within(nan, 1.0), InvalidInput);
  // A flat or single-point bank still gets a valid grid.
  const ReferenceBank flat({PointCloud{{0, 0, 0}}});
  EXPECT_EQ(flat.closest(ok).index, 0u);
  EXPECT_NEAR(flat.closest(ok).cd_l2, (0.0 + 1.0) / 2 + 0.0, 1e-12);
}

TEST(PointCloudIo, RoundTripEveryFormat) {
  std::mt19937 rng(testSeed(4));
  const PointCloud c = randomCloud(rng, 123, 10.0);
  const fs::path dir = tempDir();
  pcl::PointCloud<pcl::PointXYZ> pc;
  for (const auto& p : c)
    pc.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed((dir / "c.pcd").string(), pc), 0);
  savePointCloud((dir / "b.pcd").string(), c);
  savePointCloud((dir / "a.pcd").string(), c, /*ascii=*/true);
  savePointCloud((dir / "b.ply").string(), c);
  savePointCloud((dir / "a.ply").string(), c, /*ascii=*/true);
  for (const char* name : {"c.pcd", "b.pcd", "a.pcd", "b.ply", "a.ply"}) {
    SCOPED_TRACE(name);
    const PointCloud back = loadPointCloud((dir / name).string());
    ASSERT_EQ(back.size(), c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
      EXPECT_NEAR((back[i] - c[i]).norm(), 0.0, 1e-5 * 10);
    }
  }
}

// An extra per-point field (the `measured` label of kept points): PCL reads it by name, our reader
// still reads x y z, and a bad name or a wrong count is refused.
TEST(PointCloudIo, ExtraFieldIsWrittenBesideXyz) {
  std::mt19937 rng(testSeed(5));
  const PointCloud c = randomCloud(rng, 50, 3.0);
  ExtraField measured{"measured", std::vector<float>(50, 0.0f)};
  std::fill(measured.values.begin() + 30, measured.values.end(), 1.0f);
  const fs::path dir = tempDir();
  for (const bool ascii : {false, true}) {
    SCOPED_TRACE(ascii ? "ascii" : "binary");
    const std::string pcd = (dir / (ascii ? "m_a.pcd" : "m_b.pcd")).string();
    savePointCloud(pcd, c, ascii, &measured);
    pcl::PCLPointCloud2 blob;
    ASSERT_EQ(pcl::io::loadPCDFile(pcd, blob), 0);
    ASSERT_EQ(blob.fields.size(), 4u);
    EXPECT_EQ(blob.fields[3].name, "measured");
    ASSERT_EQ(blob.point_step, 16u);
    for (std::size_t i = 0; i < 50; ++i) {
      float v;
      std::memcpy(&v, blob.data.data() + 16 * i + 12, 4);
      EXPECT_EQ(v, measured.values[i]) << i;
    }
    const std::string ply = (dir / (ascii ? "m_a.ply" : "m_b.ply")).string();
    savePointCloud(ply, c, ascii, &measured);
    for (const std::string& path : {pcd, ply}) {
      const PointCloud back = loadPointCloud(path);
      ASSERT_EQ(back.size(), c.size()) << path;
      for (std::size_t i = 0; i < c.size(); ++i)
        EXPECT_NEAR((back[i] - c[i]).norm(), 0.0, 1e-5) << path << " " << i;
    }
  }
  ExtraField bad_name{"two words", measured.values};
  EXPECT_THROW(savePointCloud((dir / "m.pcd").string(), c, false, &bad_name), PointCloudIoError);
  ExtraField short_field{"measured", {1.0f}};
  EXPECT_THROW(savePointCloud((dir / "m.pcd").string(), c, false, &short_field), PointCloudIoError);
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void expectIoError(const fs::path& path, const std::string& fragment) {
  try {
    loadPointCloud(path.string());
    ADD_FAILURE() << "no error for " << path;
  } catch (const PointCloudIoError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
  }
}

TEST(PointCloudIo, BadFilesNameTheFileAndTheProblem) {
  const fs::path dir = tempDir();
  expectIoError(dir / "missing.pcd", "no such file");
  writeText(dir / "empty.pcd", "");
  expectIoError(dir / "empty.pcd", "empty");
  writeText(dir / "cloud.xyz", "1 2 3\n");
  expectIoError(dir / "cloud.xyz", "unknown extension");
  expectIoError(dir, "directory");
  writeText(dir / "garbage.pcd", "this is not a point cloud\n\x01\x02\x03");
  expectIoError(dir / "garbage.pcd", "unknown PCD header key");
  writeText(dir / "noxyz.pcd",
            "VERSION .7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectIoError(dir / "noxyz.pcd", "no 'x' field");
  writeText(dir / "ints.pcd",
            "VERSION .7\nFIELDS x y z\nSIZE 1 1 1\nTYPE U U U\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectIoError(dir / "ints.pcd", "FLOAT32 or FLOAT64");
  // A binary PCD cut short in its data section.
  std::mt19937 rng(1);
  savePointCloud((dir / "whole.pcd").string(), randomCloud(rng, 100));
  std::ifstream in(dir / "whole.pcd", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  writeText(dir / "truncated.pcd", bytes.substr(0, bytes.size() - 600));
  expectIoError(dir / "truncated.pcd", "truncated binary data");
  writeText(dir / "bad.ply",
            "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n1 2 3\n");
  expectIoError(dir / "bad.ply", "truncated ascii data");
  writeText(dir / "noply.ply", "solid cube\n");
  expectIoError(dir / "noply.ply", "not a PLY file");
  // A binary_compressed PCD whose LZF stream is damaged.
  pcl::PointCloud<pcl::PointXYZ> pc;
  for (int i = 0; i < 200; ++i)
    pc.push_back(pcl::PointXYZ(i * 0.1f, 1.0f, 2.0f));
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed((dir / "comp.pcd").string(), pc), 0);
  std::ifstream cin(dir / "comp.pcd", std::ios::binary);
  std::string comp((std::istreambuf_iterator<char>(cin)), std::istreambuf_iterator<char>());
  writeText(dir / "comp_cut.pcd", comp.substr(0, comp.size() - 10));
  expectIoError(dir / "comp_cut.pcd", "truncated compressed data");
  for (std::size_t i = comp.size() - 40; i < comp.size(); ++i)
    comp[i] = static_cast<char>(0xff);
  writeText(dir / "comp_bad.pcd", comp);
  expectIoError(dir / "comp_bad.pcd", "corrupt compressed data");
}

// Headers whose counts overflow or exceed the file, and files that are not regular files: a
// clear error naming the file before anything is allocated, never a crash, a bad_alloc or a hang.
TEST(PointCloudIo, HostileHeadersAndSpecialFiles) {
  const fs::path dir = tempDir();
  const std::string head = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  writeText(dir / "many.pcd", head +
                                  "WIDTH 4000000000\nHEIGHT 1\nPOINTS 4000000000\nDATA binary\n" +
                                  std::string(24, '\0'));
  expectIoError(dir / "many.pcd", "claims 4000000000 points");
  writeText(
      dir / "many_ascii.pcd",
      head + "WIDTH 100000000000000000\nHEIGHT 1\nPOINTS 100000000000000000\nDATA ascii\n1 2 3\n");
  expectIoError(dir / "many_ascii.pcd", "claims 100000000000000000 points");
  // Found by scripts/fuzz: an unknown DATA kind skipped every size check and allocated for
  // WIDTH x HEIGHT points (6e14 x 32) before it was refused.
  writeText(dir / "unknown_kind.pcd", head + "WIDTH 633333333333333\nHEIGHT 32\nDATA L \n");
  expectIoError(dir / "unknown_kind.pcd", "unknown DATA 'L'");
  writeText(dir / "wrap.pcd",
            head + "WIDTH 4294967296\nHEIGHT 4294967296\nPOINTS 0\nDATA binary\n");
  expectIoError(dir / "wrap.pcd", "WIDTH x HEIGHT overflows");
  // Many wide fields: POINTS x record size wraps in 64 bits.
  writeText(dir / "wide.pcd",
            "FIELDS x y z w\nSIZE 4 4 4 8\nTYPE F F F F\nCOUNT 1 1 1 65536\nWIDTH "
            "3000000000000000\nHEIGHT 1\n"
            "POINTS 3000000000000000\nDATA binary_compressed\n" +
                std::string(64, '\1'));
  expectIoError(dir / "wide.pcd", "overflows");
  writeText(dir / "huge.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n" +
                std::string(36, '\0'));
  expectIoError(dir / "huge.ply", "claims 1000000000000 points");
  writeText(dir / "huge_ascii.ply",
            "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n1 2 3\n");
  expectIoError(dir / "huge_ascii.ply", "claims 1000000000000 points");
  fs::remove(dir / "zero.pcd");
  fs::create_symlink("/dev/zero", dir / "zero.pcd");
  expectIoError(dir / "zero.pcd", "not a regular file");
  fs::remove(dir / "fifo.pcd");
  ASSERT_EQ(::mkfifo((dir / "fifo.pcd").c_str(), 0600), 0);
  expectIoError(dir / "fifo.pcd", "not a regular file");
  // A very compressible cloud still reads: the LZF bound is not the raw size.
  pcl::PointCloud<pcl::PointXYZ> same;
  for (int i = 0; i < 50000; ++i)
    same.push_back(pcl::PointXYZ(1.0f, 2.0f, 3.0f));
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed((dir / "same.pcd").string(), same), 0);
  EXPECT_EQ(loadPointCloud((dir / "same.pcd").string()).size(), 50000u);
}

TEST(PointCloudIo, RealScansLoad) {
  const PointCloud car6 = loadPointCloud(realScan("pcl_car6.pcd"));
  EXPECT_EQ(car6.size(), 10031u);
  EXPECT_NO_THROW(requireFiniteNonEmpty(view(car6), "car6"));
  if (const std::string path = realScan("pcn_demo_car.pcd"); !path.empty()) {
    const PointCloud pcn = loadPointCloud(path);
    EXPECT_EQ(pcn.size(), 1511u);
    // The PCN car is in the canonical frame: about unit length along x.
    const AxisAlignedBox box = boundingBox(pcn);
    EXPECT_GT(box.extent().x(), 0.6);
    EXPECT_LT(box.extent().x(), 1.2);
  } else {
    std::cout << "[ note ] pcn_demo_car.pcd not found (../shared/data/real): its check skipped\n";
  }
  const PointCloud unit = normalizeToUnitBox(car6);
  EXPECT_NEAR(boundingBox(unit).extent().maxCoeff(), 1.0, 1e-12);
}

TEST(PointCloudIo, ZeroPaddingIsDropped) {
  const PointCloud padded{{1, 2, 3}, {0, 0, 0}, {0, 0, 1}, {0, 0, 0}};
  const PointCloud kept = dropZeroPadding(padded);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[1], Eigen::Vector3d(0, 0, 1));
}

}  // namespace
}  // namespace lidar_completion

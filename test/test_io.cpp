// PCD/PLY reading and writing (core/io.h): round trips, extra fields, parity with PCL's reader,
// bad and hostile files, the real scans; atomic writes and the folder lock.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>

#include "lidar_completion/core/folder_lock.h"
#include "lidar_completion/core/io.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;
using test::randomCloud;
using test::realScan;
using test::testSeed;

fs::path tempDir() {
  return test::tempDir("lc_test_");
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

// Several extra fields (the node's point support beside `measured`): in order, each read back by
// PCL by name; repeated or coordinate names are refused.
TEST(PointCloudIo, SeveralExtraFieldsAreWrittenInOrder) {
  std::mt19937 rng(testSeed(6));
  const PointCloud c = randomCloud(rng, 20, 3.0);
  std::vector<ExtraField> fields{{"measured", std::vector<float>(20, 1.0f)},
                                 {"seen_distance", std::vector<float>(20)},
                                 {"mirror_distance", std::vector<float>(20)}};
  for (std::size_t i = 0; i < 20; ++i) {
    fields[1].values[i] = 0.01f * static_cast<float>(i);
    fields[2].values[i] = -2.0f * static_cast<float>(i);
  }
  const fs::path dir = tempDir();
  for (const bool ascii : {false, true}) {
    SCOPED_TRACE(ascii ? "ascii" : "binary");
    const std::string pcd = (dir / (ascii ? "s_a.pcd" : "s_b.pcd")).string();
    savePointCloud(pcd, c, fields, ascii);
    pcl::PCLPointCloud2 blob;
    ASSERT_EQ(pcl::io::loadPCDFile(pcd, blob), 0);
    ASSERT_EQ(blob.fields.size(), 6u);
    ASSERT_EQ(blob.point_step, 24u);
    for (std::size_t f = 0; f < 3; ++f) {
      EXPECT_EQ(blob.fields[3 + f].name, fields[f].name);
      for (std::size_t i = 0; i < 20; ++i) {
        float v;
        std::memcpy(&v, blob.data.data() + 24 * i + 12 + 4 * f, 4);
        EXPECT_EQ(v, fields[f].values[i]) << fields[f].name << " " << i;
      }
    }
    const std::string ply = (dir / (ascii ? "s_a.ply" : "s_b.ply")).string();
    savePointCloud(ply, c, fields, ascii);
    for (const std::string& path : {pcd, ply})
      EXPECT_EQ(loadPointCloud(path).size(), c.size()) << path;
  }
  std::vector<ExtraField> twice{fields[0], fields[0]};
  EXPECT_THROW(savePointCloud((dir / "t.pcd").string(), c, twice), PointCloudIoError);
  std::vector<ExtraField> coordinate{{"z", fields[0].values}};
  EXPECT_THROW(savePointCloud((dir / "t.pcd").string(), c, coordinate), PointCloudIoError);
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

TEST(AtomicWrite, ReadersSeeTheOldFileOrTheNewNeverHalf) {
  const std::filesystem::path dir = test::tempDir("lc_atomic_");
  const std::string path = (dir / "index.json").string();
  const std::string a(1 << 20, 'a'), b(1 << 19, 'b');
  writeFileAtomically(path, a);
  std::atomic<bool> done{false};
  std::size_t torn = 0, reads = 0;
  std::thread reader([&] {
    while (!done) {
      std::ifstream in(path, std::ios::binary);
      const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      torn += got != a && got != b;
      ++reads;
    }
  });
  for (int i = 0; i < 200; ++i)
    writeFileAtomically(path, i % 2 ? a : b);
  done = true;
  reader.join();
  EXPECT_EQ(torn, 0u) << "of " << reads << " reads";
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir))
    ++files;
  EXPECT_EQ(files, 1u) << "no temporary file is left";
  try {
    writeFileAtomically((dir / "missing" / "index.json").string(), a);
    ADD_FAILURE() << "a write into a missing folder succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing/index.json"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// One writer per folder: a second kFail lock is refused with the holder's pid, a kBlock lock
// waits for the holder, and the kernel's release (the object destroyed) frees the folder.
TEST(FolderLock, OneHolderAtATime) {
  const std::string dir = test::tempDir("lc_folder_lock_").string();
  std::optional<FolderLock> held;
  held.emplace(dir, FolderLock::Wait::kFail, "training run");
  EXPECT_EQ(held->path(), dir + "/.lock");
  try {
    FolderLock second(dir, FolderLock::Wait::kFail, "training run");
    ADD_FAILURE() << "a second lock on a held folder succeeded";
  } catch (const FolderBusy& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(dir), std::string::npos) << message;
    EXPECT_NE(message.find("another training run"), std::string::npos) << message;
    EXPECT_NE(message.find("process " + std::to_string(::getpid())), std::string::npos) << message;
  }
  std::atomic<bool> got{false};
  std::thread waiter([&] {
    const FolderLock blocking(dir, FolderLock::Wait::kBlock);
    got = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(got) << "a blocking lock was taken while the folder was held";
  held.reset();
  waiter.join();
  EXPECT_TRUE(got);
  EXPECT_NO_THROW(FolderLock(dir, FolderLock::Wait::kFail));
  EXPECT_THROW(FolderLock((std::filesystem::path(dir) / "missing").string()), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lidar_completion

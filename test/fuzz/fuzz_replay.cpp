// Replays every file of test/fuzz/corpus/<target>/ and test/fuzz/regressions/<target>/ through
// its target, in the normal build (ctest: test_fuzz_regressions): the seeds and every input a
// fuzzing run once crashed on must end in a documented error or a result, never a crash.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_targets.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--write-message-seeds") {
    lidar_completion::fuzz::writeMessageSeeds(argv[2]);
    return 0;
  }
  if (argc != 2) {
    std::cerr << "usage: fuzz_replay FUZZ_DIR (with corpus/<target>/ and regressions/<target>/)\n"
                 "       fuzz_replay --write-message-seeds FUZZ_DIR\n";
    return 2;
  }
  std::size_t files = 0, failures = 0;
  for (const auto& target : lidar_completion::fuzz::targets()) {
    for (const char* kind : {"corpus", "regressions"}) {
      const fs::path dir = fs::path(argv[1]) / kind / target.name;
      if (!fs::is_directory(dir))
        continue;
      std::vector<fs::path> inputs;
      for (const auto& e : fs::directory_iterator(dir))
        inputs.push_back(e.path());
      std::sort(inputs.begin(), inputs.end());
      for (const auto& input : inputs) {
        std::ifstream in(input, std::ios::binary);
        const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                      std::istreambuf_iterator<char>());
        const auto start = std::chrono::steady_clock::now();
        try {
          lidar_completion::fuzz::runOnce(
              target, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
        } catch (const std::exception& e) {
          std::cerr << "FAIL " << input << ": unexpected " << e.what() << "\n";
          ++failures;
        }
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (s > 5) {
          std::cerr << "FAIL " << input << ": " << s << " s (limit 5 s)\n";
          ++failures;
        }
        ++files;
      }
    }
  }
  std::cout << "fuzz_replay: " << files << " inputs, " << failures << " failures\n";
  return failures == 0 && files > 0 ? 0 : 1;
}

#pragma once
// Fuzz targets, one per file format that enters the package from outside. Each writes the input
// to a file (the readers take paths, as users call them) and calls the reader; the reader's
// documented error types are the expected outcome of bad input, anything else (a crash, another
// exception, a sanitizer report, a hang) is a finding. Shared by the libFuzzer binary
// (scripts/fuzz, clang + ASan/UBSan) and the regression replay in ctest (test_fuzz_regressions).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lidar_completion::fuzz {

struct Target {
  const char* name;       ///< also the corpus folder: test/fuzz/corpus/<name>/
  const char* extension;  ///< of the temporary file the input is written to
  void (*run)(const std::string& path);
};

/// Every target.
const std::vector<Target>& targets();
/// The target named `name`, or nullptr.
const Target* findTarget(const std::string& name);
/// Writes the input to a per-process file with the target's extension and runs the target on
/// it. Returns 0 (libFuzzer's convention); an unexpected exception propagates (a finding).
int runOnce(const Target& target, const std::uint8_t* data, std::size_t size);
/// Writes the seed corpora of the message targets (clouds made by our toMessage, in the targets'
/// structural encoding) into `fuzz_dir`/corpus/<target>/:
/// `fuzz_replay --write-message-seeds test/fuzz`.
void writeMessageSeeds(const std::string& fuzz_dir);

}  // namespace lidar_completion::fuzz

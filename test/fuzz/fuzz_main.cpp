// libFuzzer entry point (scripts/fuzz): the target is chosen by LC_FUZZ_TARGET.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_targets.h"

namespace {
const lidar_completion::fuzz::Target* chosen = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* name = std::getenv("LC_FUZZ_TARGET");
  if (name && std::string(name) == "list") {  // scripts/fuzz asks for the targets
    for (const auto& t : lidar_completion::fuzz::targets())
      std::printf("%s\n", t.name);
    std::exit(0);
  }
  chosen = name ? lidar_completion::fuzz::findTarget(name) : nullptr;
  if (!chosen) {
    std::fprintf(stderr, "set LC_FUZZ_TARGET to list or one of:");
    for (const auto& t : lidar_completion::fuzz::targets())
      std::fprintf(stderr, " %s", t.name);
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lidar_completion::fuzz::runOnce(*chosen, data, size);
}

#pragma once
/// Mean and percentiles of a series of timings: the benchmark programs' figures and the
/// completion node's latency on /diagnostics.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace lidar_completion {

struct LatencySummary {
  double mean = 0, p50 = 0, p90 = 0, p99 = 0, max = 0;
};

/// Nearest-rank percentiles (index size * q / 100 of the sorted values); zeros when empty.
inline LatencySummary summarize(std::vector<double> values) {
  LatencySummary s;
  if (values.empty())
    return s;
  std::sort(values.begin(), values.end());
  for (double v : values)
    s.mean += v / static_cast<double>(values.size());
  auto at = [&](std::size_t percent) {
    return values[std::min(values.size() - 1, values.size() * percent / 100)];
  };
  s.p50 = at(50);
  s.p90 = at(90);
  s.p99 = at(99);
  s.max = values.back();
  return s;
}

}  // namespace lidar_completion

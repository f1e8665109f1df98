#pragma once
#include <cstddef>
#include <functional>

namespace lidar_completion {

/// Runs task(i) for every i in [0, count) on up to num_threads threads, the calling thread
/// included; items are handed out one at a time, so uneven items balance. The first exception a
/// task throws is rethrown here after all threads have stopped.
void parallelFor(std::size_t count, int num_threads, const std::function<void(std::size_t)>& task);

}  // namespace lidar_completion

#pragma once
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace lidar_completion {

/// Runs task(i) for every i in [0, count) on up to num_threads threads, the calling thread
/// included; items are handed out one at a time, so uneven items balance. The first exception a
/// task throws is rethrown here after all threads have stopped.
void parallelFor(std::size_t count, int num_threads, const std::function<void(std::size_t)>& task);

/// parallelFor on threads that stay: for work that runs many short parallel steps per call (the
/// MMD search runs about seven per object, and starting a thread costs 30-50 us on the target
/// machines). One `run` at a time: a call made while another is running (from another thread)
/// falls back to parallelFor, so the pool is safe to share.
class WorkerPool {
 public:
  /// `threads` includes the calling thread; 1 runs everything inline.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void run(std::size_t count, const std::function<void(std::size_t)>& task);
  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void work();
  void drain();

  std::mutex run_mutex_;  ///< held for the whole of one run
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(std::size_t)>* task_ = nullptr;
  std::size_t count_ = 0, next_ = 0, busy_ = 0;
  unsigned long generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace lidar_completion

#include "lidar_completion/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace lidar_completion {

void parallelFor(std::size_t count, int num_threads, const std::function<void(std::size_t)>& task) {
  if (count == 0)
    return;
  const std::size_t workers =
      std::min<std::size_t>(count, static_cast<std::size_t>(std::max(1, num_threads)));
  if (workers == 1) {
    for (std::size_t i = 0; i < count; ++i)
      task(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  auto run = [&]() {
    for (std::size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
      try {
        task(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error)
          first_error = std::current_exception();
        next.store(count);  // stop handing out work
      }
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(workers - 1);
  for (std::size_t t = 1; t < workers; ++t)
    threads.emplace_back(run);
  run();
  for (auto& thread : threads)
    thread.join();
  if (first_error)
    std::rethrow_exception(first_error);
}

WorkerPool::WorkerPool(int threads) {
  for (int t = 1; t < threads; ++t)
    workers_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& worker : workers_)
    worker.join();
}

// Takes items until none is left; the caller holds `mutex_` on entry and exit.
void WorkerPool::drain() {
  std::unique_lock<std::mutex> lock(mutex_, std::adopt_lock);
  while (next_ < count_) {
    const std::size_t item = next_++;
    lock.unlock();
    try {
      (*task_)(item);
    } catch (...) {
      lock.lock();
      if (!error_)
        error_ = std::current_exception();
      next_ = count_;  // stop handing out work
      continue;
    }
    lock.lock();
  }
  lock.release();
}

void WorkerPool::work() {
  unsigned long seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_)
      return;
    seen = generation_;
    ++busy_;
    drain();  // unlocks around each task, holds the lock again when it returns
    if (--busy_ == 0)
      done_.notify_one();
  }
}

void WorkerPool::run(std::size_t count, const std::function<void(std::size_t)>& task) {
  std::unique_lock<std::mutex> run_lock(run_mutex_, std::try_to_lock);
  if (!run_lock.owns_lock() || workers_.empty() || count < 2) {
    parallelFor(count, run_lock.owns_lock() ? threads() : 1, task);
    return;
  }
  mutex_.lock();
  task_ = &task;
  count_ = count;
  next_ = 0;
  error_ = nullptr;
  ++generation_;
  wake_.notify_all();
  drain();
  std::unique_lock<std::mutex> lock(mutex_, std::adopt_lock);
  // Workers that woke late find no item and leave at once; wait for those still inside a task.
  done_.wait(lock, [&] { return busy_ == 0; });
  task_ = nullptr;
  if (error_) {
    std::exception_ptr error = error_;
    error_ = nullptr;
    lock.unlock();
    std::rethrow_exception(error);
  }
}

}  // namespace lidar_completion

#pragma once
/// One writer per folder: an exclusive advisory lock (flock) on DIR/.lock, held for the lifetime
/// of a FolderLock and released by the kernel when the holder exits or dies, so a crashed writer
/// never leaves a stale lock. Used by data set builds (a second build waits) and training runs
/// (a second run on the same out_dir fails at once instead of interleaving checkpoints).

#include <stdexcept>
#include <string>

namespace lidar_completion {

/// The folder is locked by another writer (FolderLock::Wait::kFail).
class FolderBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FolderLock {
 public:
  enum class Wait { kBlock, kFail };

  /// Opens (creating) `dir`/.lock, locks it and writes this process's id into it. kBlock waits for
  /// another holder; kFail throws FolderBusy naming the folder, `what` (the kind of writer, for the
  /// message) and the holder's process id. Throws std::runtime_error naming the lock file when it
  /// cannot be opened or locked. `dir` must exist.
  explicit FolderLock(const std::string& dir, Wait wait = Wait::kBlock,
                      const std::string& what = "writer");
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  /// The lock file, DIR/.lock.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace lidar_completion

#include "lidar_completion/core/folder_lock.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace lidar_completion {
namespace {

std::string holderPid(int fd) {
  char buffer[32] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof(buffer) - 1, 0);
  std::string pid(buffer, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' '))
    pid.pop_back();
  return pid.empty() ? "unknown" : pid;
}

void writePid(int fd) {
  const std::string pid = std::to_string(::getpid()) + "\n";
  // Best effort: the pid only makes a FolderBusy message more useful, so a failed write is ignored.
  if (::ftruncate(fd, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd, pid.data(), pid.size(), 0);
  }
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, Wait wait, const std::string& what)
    : path_((std::filesystem::path(dir) / ".lock").string()) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(path_ + ": cannot open the folder lock (" + std::strerror(errno) +
                             ")");
  const int operation = wait == Wait::kFail ? LOCK_EX | LOCK_NB : LOCK_EX;
  while (::flock(fd_, operation) != 0) {
    const int error = errno;
    if (error == EINTR)
      continue;
    const std::string holder = error == EWOULDBLOCK ? holderPid(fd_) : "";
    ::close(fd_);
    if (error == EWOULDBLOCK)
      throw FolderBusy(dir + ": another " + what + " (process " + holder + ") holds " + path_ +
                       "; wait for it to finish or use another folder");
    throw std::runtime_error(path_ + ": cannot lock (" + std::strerror(error) + ")");
  }
  writePid(fd_);
}

FolderLock::~FolderLock() {
  ::close(fd_);
}

}  // namespace lidar_completion

#include "pipeline/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "io/atomic_file.h"

namespace exo::pipeline {

FolderLock::FolderLock(const std::string& dir, const std::string& file)
    : path_((std::filesystem::path(dir) / file).string()) {
  io::make_dirs(dir);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path_, std::string("cannot open lock file (") + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {0};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    holder_ = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
    while (!holder_.empty() && (holder_.back() == '\n' || holder_.back() == ' ')) holder_.pop_back();
    if (holder_.empty()) holder_ = "unknown";
    ::close(fd_);
    fd_ = -1;
    return;
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    /* the lock itself is held; the pid text is only for messages */
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  if (::ftruncate(fd_, 0) != 0) {
    /* as above: only the message text is lost */
  }
  ::close(fd_);
}

}  // namespace exo::pipeline

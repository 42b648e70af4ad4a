#include "pipeline/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "io/atomic_file.h"

namespace exo::pipeline {

namespace {

/* the pid text of a lock file (what its holder wrote), "unknown" if none */
std::string read_holder(int fd) {
  char buf[32] = {0};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string h = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
  while (!h.empty() && (h.back() == '\n' || h.back() == ' ')) h.pop_back();
  /* a pid, or nothing: the file's content is never quoted otherwise */
  if (h.empty() || h.find_first_not_of("0123456789") != std::string::npos) h = "unknown";
  return h;
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, const std::string& file)
    : path_((std::filesystem::path(dir) / file).string()) {
  /* the folder and the lock file must be what they say: a symbolic link planted at either (by anyone who can
     write into the run folder) would otherwise have the lock truncate any file this user can write */
  io::make_real_dir(dir);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd_ < 0 && errno == ELOOP)
    throw InputError(path_, "the lock file is a symbolic link; it is never followed: remove the link");
  if (fd_ < 0) throw InputError(path_, std::string("cannot open lock file (") + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path_, "the lock file is not a regular file (a FIFO, a device or a folder): remove it");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    holder_ = read_holder(fd_);
    ::close(fd_);
    fd_ = -1;
    return;
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    /* the lock itself is held; the pid text is only for messages */
  }
}


std::string lock_holder(const std::string& dir, const std::string& file) {
  const std::string path = (std::filesystem::path(dir) / file).string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return "";
  struct stat st {};
  std::string holder;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_SH | LOCK_NB) != 0) holder = read_holder(fd);
  ::close(fd);  // a shared lock taken here is released with the descriptor
  return holder;
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  if (::ftruncate(fd_, 0) != 0) {
    /* as above: only the message text is lost */
  }
  ::close(fd_);
}

}  // namespace exo::pipeline

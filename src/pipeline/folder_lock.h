// One process at a time in a folder: an flock on <dir>/<file> holding the owner's pid. The kernel releases it when
// the process dies, so a crash never leaves a stale lock. The runner holds ".run.lock" in the run folder for a
// whole run; every stage, whether the runner started it or a user ran it by hand, holds ".stage.lock" in its stage
// folder while it works there. Neither the folder nor the lock file is ever followed through a symbolic link, and
// a lock file that is not a regular file is refused: whoever can write into a run folder cannot have a lock
// truncate a file elsewhere.
#pragma once

#include <string>

namespace exo::pipeline {

/// The lock file a stage holds in its own folder.
inline constexpr const char* kStageLockFile = ".stage.lock";
/// The lock file the runner holds in the run folder.
inline constexpr const char* kRunLockFile = ".run.lock";

/// Tries once (never waits) to take the lock `file` in `dir` (created); held() tells whether it did.
class FolderLock {
 public:
  /// Throws InputError naming the lock file when it cannot be opened, is a symbolic link or is not a regular file,
  /// or naming `dir` when that is a symbolic link or not a folder (io::make_real_dir).
  FolderLock(const std::string& dir, const std::string& file);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  bool held() const { return fd_ >= 0; }
  /// When not held: the pid the holder wrote ("unknown" if none).
  const std::string& holder() const { return holder_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::string holder_;
};

/// Whether another process holds the lock `file` in `dir`, without creating or changing anything (a read-only
/// question: `exo-pipeline status`): the holder's pid ("unknown" if it wrote none), or "" when the lock file does
/// not exist, is not a regular file or is free.
std::string lock_holder(const std::string& dir, const std::string& file);

}  // namespace exo::pipeline

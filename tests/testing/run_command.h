// Runs a shell command for end-to-end tests and returns its exit code and combined output.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace exo::testing {

struct CommandResult {
  int exit_code = -1;  ///< the exit status, or 128 + signal.
  std::string output;  ///< stdout and stderr together.
};

/// Runs `cmd` with /bin/sh, stderr merged into stdout.
inline CommandResult run_command(const std::string& cmd) {
  CommandResult r;
  FILE* f = ::popen((cmd + " 2>&1").c_str(), "r");
  if (f == nullptr) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) r.output.append(buf, n);
  const int status = ::pclose(f);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

/// The path of a built executable in build/bin.
inline std::string bin(const std::string& name) { return std::string(EXO_BINARY_DIR) + "/bin/" + name; }

}  // namespace exo::testing

// Progress with ETA for anything slower than a few seconds: a redrawn line when the stream is a terminal,
// periodic plain lines otherwise (logs, CI). In core so that stages, the study layer and tools report alike.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

namespace exo {

/// Reports progress of `total` units of work (steps, iterations, episodes) on a C stream (default stderr).
class Progress {
 public:
  /// `label` prefixes every line; `unit` names the work ("steps"); plain lines come at most every
  /// `plain_interval_s` seconds when the stream is not a terminal.
  Progress(std::string label, double total, std::string unit, std::FILE* stream = stderr,
           double plain_interval_s = 10.0);
  /// Work already done before this process started (a resumed run): the ETA is computed from the rate of the work
  /// done since, not from `resumed_at` units in no time.
  void resume_from(double resumed_at) { resumed_at_ = resumed_at; }
  /// Records that `done` units are complete; `extra` is appended (for example "best cost 3.2").
  void update(double done, std::string_view extra = {});
  /// Prints the final line (always).
  void finish(std::string_view extra = {});
  /// Seconds since construction.
  double elapsed_s() const;

  /// The seconds left at this process's own rate: `elapsed` seconds did done − resumed_at units, total − done
  /// remain. NaN before any unit of this process's own is done.
  static double eta_s(double elapsed, double done, double total, double resumed_at);

  /// "1.5 s", "2.3 min", "1.2 h".
  static std::string format_duration(double seconds);

 private:
  std::string line(double done, std::string_view extra) const;
  std::string label_;
  double total_;
  std::string unit_;
  std::FILE* stream_;
  double plain_interval_s_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  bool printed_ = false;
  double resumed_at_ = 0;
};

}  // namespace exo

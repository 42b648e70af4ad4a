#include "core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace exo {

Progress::Progress(std::string label, double total, std::string unit, std::FILE* stream, double plain_interval_s)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      stream_(stream),
      plain_interval_s_(plain_interval_s),
      tty_(::isatty(::fileno(stream)) == 1),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string Progress::format_duration(double s) {
  char buf[32];
  if (!std::isfinite(s)) return "?";
  if (s < 90) {
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  } else if (s < 5400) {
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  }
  return buf;
}

double Progress::eta_s(double elapsed, double done, double total, double resumed_at) {
  /* the rate of this process's own work: a resumed run did resumed_at units before it started */
  const double here = done - resumed_at;
  return here > 0 ? std::max(0.0, elapsed * (total - done) / here) : NAN;
}

std::string Progress::line(double done, std::string_view extra) const {
  const double t = elapsed_s();
  const double frac = total_ > 0 ? std::min(1.0, done / total_) : 0.0;
  const double eta = eta_s(t, done, total_, resumed_at_);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s %3.0f%% %.6g/%.6g %s, %s elapsed, ETA %s", label_.c_str(), 100 * frac, done,
                total_, unit_.c_str(), format_duration(t).c_str(), std::isfinite(eta) ? format_duration(eta).c_str() : "?");
  std::string s = buf;
  if (!extra.empty()) {
    s += " | ";
    s += extra;
  }
  return s;
}

void Progress::update(double done, std::string_view extra) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (tty_) {
    if (printed_ && since < 0.2) return;
    std::fprintf(stream_, "\r\033[K%s", line(done, extra).c_str());
  } else {
    if (printed_ ? since < plain_interval_s_ : since < std::min(2.0, plain_interval_s_)) return;
    std::fprintf(stream_, "%s\n", line(done, extra).c_str());
  }
  std::fflush(stream_);
  last_print_ = now;
  printed_ = true;
}

void Progress::finish(std::string_view extra) {
  std::fprintf(stream_, "%s%s\n", tty_ ? "\r\033[K" : "", line(total_, extra).c_str());
  std::fflush(stream_);
}

}  // namespace exo

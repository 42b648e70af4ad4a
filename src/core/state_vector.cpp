#include "core/state_vector.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace exo {

namespace {
constexpr double kMaxExactInt = 9007199254740992.0;  // 2^53

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
}  // namespace

std::size_t StateWriter::begin(std::int64_t tag, int version) {
  put_int(tag);
  put_int(version);
  out_.push_back(0.0);  // length, set by end()
  return out_.size();
}

void StateWriter::end(std::size_t block) {
  EXO_DEMAND(block >= 1 && block <= out_.size(), "state writer: end() of an unknown block");
  out_[block - 1] = static_cast<double>(out_.size() - block);
}

void StateWriter::put_int(std::int64_t v) {
  EXO_DEMAND(static_cast<double>(v < 0 ? -v : v) <= kMaxExactInt, "state writer: integer beyond 2^53");
  out_.push_back(static_cast<double>(v));
}

void StateReader::fail(std::string_view what) const { throw InputError(where_, what); }

double StateReader::get() {
  if (pos_ >= in_.size()) fail("ends early (after " + std::to_string(in_.size()) + " values)");
  return in_[pos_++];
}

std::span<const double> StateReader::get(std::size_t n) {
  if (n > remaining())
    fail("ends early (" + std::to_string(n) + " values wanted, " + std::to_string(remaining()) + " left)");
  const std::span<const double> s = in_.subspan(pos_, n);
  pos_ += n;
  return s;
}

double StateReader::get_finite(std::string_view what) {
  const double v = get();
  if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
  return v;
}

std::int64_t StateReader::get_int(std::string_view what, std::int64_t lo, std::int64_t hi) {
  const double v = get();
  if (!(std::isfinite(v) && v == std::floor(v) && std::abs(v) <= kMaxExactInt && v >= static_cast<double>(lo) &&
        v <= static_cast<double>(hi))) {
    fail(std::string(what) + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
         "], got " + num(v));
  }
  return static_cast<std::int64_t>(v);
}

StateReader StateReader::block(std::int64_t tag, int version, std::string_view name) {
  const std::string n(name);
  if (remaining() < 3) fail(n + " block: missing (" + std::to_string(remaining()) + " values left)");
  const double t = in_[pos_], v = in_[pos_ + 1], len = in_[pos_ + 2];
  if (t != static_cast<double>(tag)) fail(n + " block: not found (another state layout)");
  if (v != static_cast<double>(version))
    fail(n + " block: expected version " + std::to_string(version) + ", got " + num(v));
  pos_ += 3;
  if (!(len >= 0 && len == std::floor(len) && len <= static_cast<double>(remaining())))
    fail(n + " block: length " + num(len) + " does not fit the " + std::to_string(remaining()) +
         " values left");
  const auto body = static_cast<std::size_t>(len);
  StateReader r(in_.subspan(pos_, body), where_ + ": " + n);
  pos_ += body;
  return r;
}

void StateReader::expect_end() const {
  if (remaining() != 0) fail(std::to_string(remaining()) + " values too many");
}

}  // namespace exo

// Flat numeric states (rl::Env::snapshot_state(): the mid-episode state of an environment, stored in training
// checkpoints): nested blocks of doubles, each opened by a header {tag, version, length}, so that a state of
// another layout, version or size is an InputError naming the block, never undefined behaviour. Each layer writes
// its own block (sim, control, gait, env) and reads it back with the same calls in the same order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace exo {

/// Appends blocks and values to a vector of doubles.
class StateWriter {
 public:
  explicit StateWriter(std::vector<double>& out) : out_(out) {}
  /// Opens a block; returns its handle for end(). `tag` identifies the layout (a small integer per block type).
  std::size_t begin(std::int64_t tag, int version);
  /// Closes the block `begin` opened: writes its length (the values after the header).
  void end(std::size_t block);
  void put(double v) { out_.push_back(v); }
  void put(std::span<const double> v) { out_.insert(out_.end(), v.begin(), v.end()); }
  /// Integers and flags are stored as exact doubles (|v| ≤ 2^53).
  void put_int(std::int64_t v);
  void put_bool(bool v) { out_.push_back(v ? 1.0 : 0.0); }

 private:
  std::vector<double>& out_;
};

/// Reads what a StateWriter wrote; every mismatch is an InputError "<where>: <block>: <problem>".
class StateReader {
 public:
  StateReader(std::span<const double> in, std::string where) : in_(in), where_(std::move(where)) {}
  /// Reads the header of the block `name` and returns a reader over its body (this reader skips past it);
  /// InputError when the tag, version or length does not match.
  StateReader block(std::int64_t tag, int version, std::string_view name);
  double get();
  /// The next `n` values.
  std::span<const double> get(std::size_t n);
  /// A finite value (InputError naming `what` otherwise).
  double get_finite(std::string_view what);
  /// An integer in [lo, hi] (InputError naming `what` when not integral or out of range).
  std::int64_t get_int(std::string_view what, std::int64_t lo, std::int64_t hi);
  bool get_bool(std::string_view what) { return get_int(what, 0, 1) != 0; }
  /// Values left in this block.
  std::size_t remaining() const { return in_.size() - pos_; }
  /// InputError unless every value of this block was read.
  void expect_end() const;
  /// InputError "<where>: <what>".
  [[noreturn]] void fail(std::string_view what) const;

 private:
  std::span<const double> in_;
  std::size_t pos_ = 0;
  std::string where_;
};

}  // namespace exo

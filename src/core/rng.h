// Seeded random numbers. There is no global generator: every random draw takes an Rng passed explicitly.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <string_view>

namespace exo {

/// A seeded 64-bit generator (std::mt19937_64) whose state can be saved and restored bit for bit.
class Rng {
 public:
  using result_type = std::uint64_t;

  /// A generator seeded with `seed`; the same seed gives the same sequence on every platform.
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  result_type operator()() { return engine_(); }
  static constexpr result_type min() { return std::mt19937_64::min(); }
  static constexpr result_type max() { return std::mt19937_64::max(); }

  /// Uniform in [lo, hi), computed from one draw without std::uniform_real_distribution
  /// (whose algorithm differs between standard libraries).
  double uniform(double lo = 0.0, double hi = 1.0);
  /// Standard normal N(0, 1) by Box–Muller on two uniform draws (portable, unlike std::normal_distribution).
  double normal();
  /// Uniform integer in [0, n), n ≥ 1 (rejection sampling, unbiased).
  std::uint64_t below(std::uint64_t n);

  /// The full engine state as text (std::mt19937_64's stream format), for checkpoints.
  std::string save_state() const;
  /// Restores a state produced by save_state(); throws InputError on malformed text.
  void load_state(const std::string& text);

 private:
  std::mt19937_64 engine_;
};

/// A stable 64-bit hash of text (FNV-1a followed by a SplitMix64 finaliser); identical on every platform.
std::uint64_t stable_hash64(std::string_view text);

/// The seed of a named consumer (a stage, an episode, a worker) derived from a parent seed: stable, and
/// different names give statistically independent seeds.
std::uint64_t derive_seed(std::uint64_t parent_seed, std::string_view name);

}  // namespace exo

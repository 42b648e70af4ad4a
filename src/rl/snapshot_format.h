// The trainer's checkpoint format, shared by the training loop (trainer.cpp) and the snapshot code (snapshot.cpp):
// the format tag, the policy's options as text, and the value rules every restored array is checked against.
// Internal to src/rl.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "rl/trainer.h"

namespace exo::rl {

inline constexpr const char* kFormat = "exorehab.rl.trainer/2";  // /2: optimised-return episode windows

/// The policy options of a trainer, its sizes taken from the environment where the options leave them 0.
inline PolicyOptions resolved_policy(const TrainerOptions& o, const VecEnv& env) {
  PolicyOptions p = o.policy;
  if (p.observation_size == 0) p.observation_size = env.observation_size();
  if (p.action_size == 0) p.action_size = env.action_size();
  return p;
}

/// A vector of numbers as doubles (checkpoints store doubles).
template <typename V>
inline std::vector<double> to_doubles(const V& v) {
  std::vector<double> out(v.size());
  for (int i = 0; i < static_cast<int>(v.size()); ++i) out[i] = static_cast<double>(v[i]);
  return out;
}

/// "obs=18 act=4 activation=tanh actor=512,512 critic=512,512 std0=0.5 normalize=1" and back; decoding throws
/// InputError naming the checkpoint's policy/options on anything else.
std::string encode_policy_options(const PolicyOptions& p, bool normalize);
std::pair<PolicyOptions, bool> decode_policy_options(const std::string& text);

/// Checks every array of `names` present in `s` against its value rule (finite, a probability, a count, ...);
/// throws InputError naming `source` and the array.
void check_snapshot_values(const Snapshot& s, const std::string& source, const std::vector<std::string>& names);
/// Every array a value rule covers ("counters" first).
std::vector<std::string> all_checked_arrays();

}  // namespace exo::rl

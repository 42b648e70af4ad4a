// The trainer's snapshots: what a checkpoint holds (Trainer::snapshot), how a resume checks and restores it
// (Trainer::restore), the published policy's part of it (policy_snapshot) and the policy read back from it
// (SnapshotPolicy).
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "core/error.h"
#include "rl/snapshot_format.h"
#include "rl/trainer.h"

namespace exo::rl {

namespace {

std::string widths(const std::vector<int>& w) {
  std::string s;
  for (size_t i = 0; i < w.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(w[i]);
  }
  return s.empty() ? "-" : s;
}



/* What the values of each snapshot array must be (checked on restore and by SnapshotPolicy, so that a checkpoint
   whose trailer is intact but whose numbers are not is refused by name instead of producing NaN actions). */
enum class ValueRule {
  kFloat,          ///< finite and within float range (float parameters and Adam first moments).
  kFloatNonNeg,    ///< the same and ≥ 0 (Adam second moments).
  kFinite,         ///< finite (means, returns, observations).
  kNonNegative,    ///< finite and ≥ 0 (variances, seconds).
  kPositive,       ///< finite and > 0 (sample counts, which start at 1e-4).
  kWholeNonNeg,    ///< a whole number ≥ 0 within 2^53 (step counters, lengths, episode numbers).
};

const std::map<std::string, ValueRule>& value_rules() {
  using R = ValueRule;
  static const std::map<std::string, ValueRule> rules = {
      {"policy/params", R::kFloat},
      {"policy/adam_m", R::kFloat},
      {"policy/adam_v", R::kFloatNonNeg},
      {"policy/adam_t", R::kWholeNonNeg},
      {"obs_norm/mean", R::kFinite},
      {"obs_norm/var", R::kNonNegative},
      {"obs_norm/count", R::kPositive},
      {"disc/params", R::kFloat},
      {"disc/adam_m", R::kFloat},
      {"disc/adam_v", R::kFloatNonNeg},
      {"disc/adam_t", R::kWholeNonNeg},
      {"disc_norm/mean", R::kFinite},
      {"disc_norm/var", R::kNonNegative},
      {"disc_norm/count", R::kPositive},
      {"reward_norm/mean", R::kFinite},
      {"reward_norm/var", R::kNonNegative},
      {"reward_norm/count", R::kPositive},
      {"reward_norm/returns", R::kFinite},
      {"episodes/current_return", R::kFinite},
      {"episodes/current_optimised_return", R::kFinite},
      {"episodes/current_length", R::kWholeNonNeg},
      {"episodes/window_returns", R::kFinite},
      {"episodes/window_optimised_returns", R::kFinite},
      {"episodes/window_lengths", R::kWholeNonNeg},
      {"venv/observations", R::kFinite},
      {"venv/episodes", R::kWholeNonNeg},
  };
  return rules;
}

std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/* Throws InputError "<source>: <name>[i] is NaN" (or the rule's problem) for the first value of v[begin, end)
   breaking `rule`. */
void check_values(const std::string& source, const std::string& name, const std::vector<double>& v, ValueRule rule,
                  std::size_t begin = 0, std::size_t end = SIZE_MAX) {
  for (std::size_t i = begin; i < std::min(end, v.size()); ++i) {
    const double x = v[i];
    const std::string at = name + "[" + std::to_string(i) + "]";
    if (!std::isfinite(x)) throw InputError(source, at + " is " + number(x));
    const char* problem = nullptr;
    switch (rule) {
      case ValueRule::kFloat:
        if (std::abs(x) > FLT_MAX) problem = "outside the float range";
        break;
      case ValueRule::kFloatNonNeg:
        if (std::abs(x) > FLT_MAX) problem = "outside the float range";
        else if (x < 0) problem = "negative";
        break;
      case ValueRule::kFinite:
        break;
      case ValueRule::kNonNegative:
        if (x < 0) problem = "negative";
        break;
      case ValueRule::kPositive:
        if (!(x > 0)) problem = "not positive";
        break;
      case ValueRule::kWholeNonNeg:
        if (x < 0) problem = "negative";
        else if (x != std::floor(x) || x > 9007199254740992.0) problem = "not a whole number";
        break;
    }
    if (problem) throw InputError(source, at + " = " + number(x) + " is " + problem);
  }
}

}  // namespace

/* "obs=18 act=4 activation=tanh actor=512,512 critic=512,512 std0=0.5 normalize=1" */
std::string encode_policy_options(const PolicyOptions& p, bool normalize) {
  char std0[40];
  std::snprintf(std0, sizeof std0, "%.17g", p.initial_std);
  return "obs=" + std::to_string(p.observation_size) + " act=" + std::to_string(p.action_size) +
         " activation=" + (p.activation == Activation::kTanh ? "tanh" : "relu") + " actor=" + widths(p.actor_hidden) +
         " critic=" + widths(p.critic_hidden) + " std0=" + std0 + " normalize=" + (normalize ? "1" : "0");
}

std::pair<PolicyOptions, bool> decode_policy_options(const std::string& text) {
  PolicyOptions p;
  bool normalize = true;
  std::map<std::string, std::string> kv;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = std::min(text.find(' ', pos), text.size());
    const std::string item = text.substr(pos, end - pos);
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw InputError("checkpoint policy/options", "expected key=value, got \"" + item + "\"");
    kv[item.substr(0, eq)] = item.substr(eq + 1);
    pos = end + 1;
  }
  auto get = [&](const std::string& k) -> const std::string& {
    auto it = kv.find(k);
    if (it == kv.end()) throw InputError("checkpoint policy/options", "missing " + k);
    return it->second;
  };
  auto list = [&](const std::string& v) {
    std::vector<int> w;
    if (v == "-") return w;
    size_t a = 0;
    while (a <= v.size()) {
      const size_t b = std::min(v.find(',', a), v.size());
      w.push_back(std::stoi(v.substr(a, b - a)));
      a = b + 1;
    }
    return w;
  };
  try {
    p.observation_size = std::stoi(get("obs"));
    p.action_size = std::stoi(get("act"));
    p.activation = get("activation") == "relu" ? Activation::kRelu : Activation::kTanh;
    p.actor_hidden = list(get("actor"));
    p.critic_hidden = list(get("critic"));
    p.initial_std = std::stod(get("std0"));
    normalize = get("normalize") == "1";
  } catch (const std::logic_error&) {
    throw InputError("checkpoint policy/options", "malformed number in \"" + text + "\"");
  }
  if (auto e = p.validate()) throw InputError("checkpoint policy/options", *e);
  return {p, normalize};
}

/* The one value check of snapshot arrays: every array of `names` present in `s` against its rule; "counters" is
   {iteration, steps, gradient steps, episodes} (whole, ≥ 0) and the seconds spent (≥ 0). */
void check_snapshot_values(const Snapshot& s, const std::string& source, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    const auto it = s.arrays.find(name);
    if (it == s.arrays.end()) continue;  // missing arrays are reported where they are read
    if (name == "counters") {
      check_values(source, name, it->second, ValueRule::kWholeNonNeg, 0, 4);
      check_values(source, name, it->second, ValueRule::kNonNegative, 4);
      continue;
    }
    check_values(source, name, it->second, value_rules().at(name));
  }
}

std::vector<std::string> all_checked_arrays() {
  std::vector<std::string> names{"counters"};
  for (const auto& [name, rule] : value_rules()) names.push_back(name);
  return names;
}

SnapshotPolicy::SnapshotPolicy(const Snapshot& s, const std::string& source)
    : policy_([&] {
        auto it = s.texts.find("policy/options");
        if (it == s.texts.end()) throw InputError(source, "missing text \"policy/options\"");
        return decode_policy_options(it->second).first;
      }()) {
  normalize_ = decode_policy_options(s.texts.at("policy/options")).second;
  source_ = source;
  auto arr = [&](const std::string& k, size_t n) -> const std::vector<double>& {
    auto it = s.arrays.find(k);
    if (it == s.arrays.end() || it->second.size() != n)
      throw InputError(source, "array \"" + k + "\" is missing or has the wrong size");
    return it->second;
  };
  check_snapshot_values(s, source, {"policy/params", "obs_norm/mean", "obs_norm/var", "obs_norm/count"});
  const auto& p = arr("policy/params", policy_.num_params());
  params_.resize(policy_.num_params());
  for (int i = 0; i < params_.size(); ++i) params_[i] = static_cast<float>(p[i]);
  const int n = policy_.options().observation_size;
  normalizer_ = RunningNormalizer(n);
  normalizer_.mean = Eigen::Map<const Eigen::VectorXd>(arr("obs_norm/mean", n).data(), n);
  normalizer_.var = Eigen::Map<const Eigen::VectorXd>(arr("obs_norm/var", n).data(), n);
  normalizer_.count = arr("obs_norm/count", 1)[0];
}

Eigen::MatrixXd SnapshotPolicy::act(const Eigen::MatrixXd& raw_obs) const {
  Eigen::MatrixXf x;
  if (normalize_)
    normalizer_.normalize<float>(raw_obs, x);
  else
    x = raw_obs.cast<float>();
  return policy_.mean_action(params_.data(), x, ws_).cast<double>();
}

Snapshot Trainer::snapshot() const {
  Snapshot s;
  auto& A = s.arrays;
  A["policy/params"] = to_doubles(params_);
  A["policy/adam_m"] = to_doubles(adam_.m);
  A["policy/adam_v"] = to_doubles(adam_.v);
  A["policy/adam_t"] = {static_cast<double>(adam_.t)};
  A["obs_norm/mean"] = to_doubles(obs_norm_.mean);
  A["obs_norm/var"] = to_doubles(obs_norm_.var);
  A["obs_norm/count"] = {obs_norm_.count};
  if (disc_) {
    A["disc/params"] = to_doubles(disc_params_);
    A["disc/adam_m"] = to_doubles(disc_adam_.m);
    A["disc/adam_v"] = to_doubles(disc_adam_.v);
    A["disc/adam_t"] = {static_cast<double>(disc_adam_.t)};
    A["disc_norm/mean"] = to_doubles(disc_norm_.mean);
    A["disc_norm/var"] = to_doubles(disc_norm_.var);
    A["disc_norm/count"] = {disc_norm_.count};
  }
  A["reward_norm/mean"] = to_doubles(return_norm_.mean);
  A["reward_norm/var"] = to_doubles(return_norm_.var);
  A["reward_norm/count"] = {return_norm_.count};
  A["reward_norm/returns"] = to_doubles(running_returns_);
  A["counters"] = {static_cast<double>(iteration_), static_cast<double>(steps_),
                   static_cast<double>(gradient_steps_), static_cast<double>(episodes_done_), elapsed_s_};
  A["episodes/current_return"] = ep_return_;
  A["episodes/current_optimised_return"] = ep_opt_return_;
  A["episodes/current_length"] = to_doubles(ep_length_);
  A["episodes/window_returns"] = std::vector<double>(window_returns_.begin(), window_returns_.end());
  A["episodes/window_optimised_returns"] =
      std::vector<double>(window_opt_returns_.begin(), window_opt_returns_.end());
  A["episodes/window_lengths"] = std::vector<double>(window_lengths_.begin(), window_lengths_.end());
  const VecEnvState vs = env_.snapshot();
  A["venv/observations"] = std::vector<double>(vs.observations.data(), vs.observations.data() + vs.observations.size());
  A["venv/episodes"] = to_doubles(vs.episodes);
  for (size_t e = 0; e < vs.env_states.size(); ++e) A["venv/env_state/" + std::to_string(e)] = vs.env_states[e];
  s.texts["format"] = kFormat;
  s.texts["policy/options"] = encode_policy_options(policy_.options(), options_.normalize_observations);
  s.texts["rng/actions"] = action_rng_.save_state();
  s.texts["rng/minibatches"] = shuffle_rng_.save_state();
  s.texts["rng/discriminator"] = disc_rng_.save_state();
  s.texts["seed"] = std::to_string(options_.seed);
  s.texts["venv/seed"] = std::to_string(env_.seed());
  s.texts["shape"] = std::to_string(policy_.num_params()) + " " + std::to_string(disc_ ? disc_->num_params() : 0) +
                     " " + std::to_string(env_.size());
  return s;
}

void Trainer::restore(const Snapshot& s, const std::string& source) {
  auto text = [&](const std::string& k) -> const std::string& {
    auto it = s.texts.find(k);
    if (it == s.texts.end()) throw InputError(source, "missing text \"" + k + "\"");
    return it->second;
  };
  auto arr = [&](const std::string& k, long expect) -> const std::vector<double>& {
    auto it = s.arrays.find(k);
    if (it == s.arrays.end()) throw InputError(source, "missing array \"" + k + "\"");
    if (expect >= 0 && static_cast<long>(it->second.size()) != expect)
      throw InputError(source, "array \"" + k + "\": expected " + std::to_string(expect) + " values, got " +
                                   std::to_string(it->second.size()));
    return it->second;
  };
  if (text("format") != kFormat) throw InputError(source, "expected format " + std::string(kFormat) + ", got " + text("format"));
  const Snapshot mine = snapshot();
  if (text("shape") != mine.texts.at("shape"))
    throw InputError(source, "expected network/env shape \"" + mine.texts.at("shape") + "\", got \"" +
                                 text("shape") + "\" (different configuration)");
  /* the options the networks were built with: a checkpoint of another config (or an edited one) is refused */
  if (text("policy/options") != mine.texts.at("policy/options"))
    throw InputError(source, "expected policy options \"" + mine.texts.at("policy/options") + "\" (this config's), "
                             "got \"" + text("policy/options") + "\"");
  check_snapshot_values(s, source, all_checked_arrays());
  auto fill = [](Eigen::VectorXf& v, const std::vector<double>& d) {
    v.resize(d.size());
    for (size_t i = 0; i < d.size(); ++i) v[i] = static_cast<float>(d[i]);
  };
  const int np = policy_.num_params(), n = env_.observation_size(), N = env_.size();
  fill(params_, arr("policy/params", np));
  fill(adam_.m, arr("policy/adam_m", np));
  fill(adam_.v, arr("policy/adam_v", np));
  adam_.t = static_cast<std::int64_t>(arr("policy/adam_t", 1)[0]);
  obs_norm_.mean = Eigen::Map<const Eigen::VectorXd>(arr("obs_norm/mean", n).data(), n);
  obs_norm_.var = Eigen::Map<const Eigen::VectorXd>(arr("obs_norm/var", n).data(), n);
  obs_norm_.count = arr("obs_norm/count", 1)[0];
  if (disc_) {
    const int nd = disc_->num_params();
    fill(disc_params_, arr("disc/params", nd));
    fill(disc_adam_.m, arr("disc/adam_m", nd));
    fill(disc_adam_.v, arr("disc/adam_v", nd));
    disc_adam_.t = static_cast<std::int64_t>(arr("disc/adam_t", 1)[0]);
    disc_norm_.mean = Eigen::Map<const Eigen::VectorXd>(arr("disc_norm/mean", n).data(), n);
    disc_norm_.var = Eigen::Map<const Eigen::VectorXd>(arr("disc_norm/var", n).data(), n);
    disc_norm_.count = arr("disc_norm/count", 1)[0];
  }
  return_norm_.mean[0] = arr("reward_norm/mean", 1)[0];
  return_norm_.var[0] = arr("reward_norm/var", 1)[0];
  return_norm_.count = arr("reward_norm/count", 1)[0];
  running_returns_ = Eigen::Map<const Eigen::VectorXd>(arr("reward_norm/returns", N).data(), N);
  const auto& c = arr("counters", 5);
  /* the observation normaliser has seen one observation per env step, from SB3's 1e-4 on (none without it) */
  const double seen = options_.normalize_observations ? c[1] : 0.0;
  if (std::abs(obs_norm_.count - (1e-4 + seen)) > 1e-9 * (1 + seen))
    throw InputError(source, "obs_norm/count " + std::to_string(obs_norm_.count) + " does not fit " +
                                 std::to_string(static_cast<long long>(c[1])) + " steps trained");
  iteration_ = static_cast<std::int64_t>(c[0]);
  steps_ = static_cast<std::int64_t>(c[1]);
  gradient_steps_ = static_cast<std::int64_t>(c[2]);
  episodes_done_ = static_cast<std::int64_t>(c[3]);
  elapsed_s_ = c[4];
  ep_return_ = arr("episodes/current_return", N);
  ep_opt_return_ = arr("episodes/current_optimised_return", N);
  const auto& len = arr("episodes/current_length", N);
  for (int e = 0; e < N; ++e) ep_length_[e] = static_cast<std::int64_t>(len[e]);
  const auto& wr = arr("episodes/window_returns", -1);
  const auto& wl = arr("episodes/window_lengths", static_cast<long>(wr.size()));
  window_returns_.assign(wr.begin(), wr.end());
  window_lengths_.assign(wl.begin(), wl.end());
  const auto& wo = arr("episodes/window_optimised_returns", static_cast<long>(wr.size()));
  window_opt_returns_.assign(wo.begin(), wo.end());
  VecEnvState vs;
  vs.observations = Eigen::Map<const Eigen::MatrixXd>(arr("venv/observations", static_cast<long>(n) * N).data(), n, N);
  for (double v : arr("venv/episodes", N)) vs.episodes.push_back(static_cast<std::int64_t>(v));
  for (int e = 0; e < N; ++e) vs.env_states.push_back(arr("venv/env_state/" + std::to_string(e), -1));
  if (text("venv/seed") != std::to_string(env_.seed()))
    throw InputError(source, "expected environment seed " + std::to_string(env_.seed()) + ", got " +
                                 text("venv/seed"));
  try {
    env_.restore(vs);
  } catch (const InputError& e) {
    throw InputError(source, e.what());
  }
  /* environments without a state snapshot restart their episode: their partial returns restart too */
  for (int e = 0; e < N; ++e)
    if (vs.env_states[e].empty() || !env_.env(e).snapshot_state()) {
      ep_return_[e] = 0.0;
      ep_opt_return_[e] = 0.0;
      ep_length_[e] = 0;
    }
  action_rng_.load_state(text("rng/actions"));
  shuffle_rng_.load_state(text("rng/minibatches"));
  disc_rng_.load_state(text("rng/discriminator"));
}

Snapshot policy_snapshot(const Snapshot& full) {
  Snapshot out;
  for (const char* k : {"counters", "policy/params", "obs_norm/mean", "obs_norm/var", "obs_norm/count"}) {
    const auto it = full.arrays.find(k);
    if (it != full.arrays.end()) out.arrays.insert(*it);
  }
  /* the wall time trained (the counters' last) is the log's, not the policy's: without it the published policy is a
     function of the config alone, the same bytes from every training run */
  if (auto it = out.arrays.find("counters"); it != out.arrays.end() && it->second.size() == 5) it->second[4] = 0;
  for (const char* k : {"format", "policy/options"}) {
    const auto it = full.texts.find(k);
    if (it != full.texts.end()) out.texts.insert(*it);
  }
  return out;
}

}  // namespace exo::rl

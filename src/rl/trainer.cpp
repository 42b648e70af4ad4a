#include "rl/trainer.h"

#include "rl/snapshot_format.h"

#include "core/log_columns.h"

#include <algorithm>
#include <cfloat>
#include <cstdint>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace exo::rl {

namespace {

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = static_cast<long>(s + 0.5);
  char b[32];
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

}  // namespace

std::optional<std::string> TrainerOptions::validate() const {
  if (total_steps < 1) return "trainer: expected total_steps ≥ 1, got " + std::to_string(total_steps);
  if (threads < 1) return "trainer: expected threads ≥ 1, got " + std::to_string(threads);
  if (normalize_rewards && !(reward_clip > 0)) return "trainer: expected reward_clip > 0";
  if (episode_window < 1) return "trainer: expected episode_window ≥ 1, got " + std::to_string(episode_window);
  if (auto e = ppo.validate()) return *e;
  if (gail.enabled) {
    if (auto e = gail.discriminator.validate()) return *e;
    if (gail.warmup_iterations < 0 || gail.warmup_updates < 0) return "gail: expected warm-up counts ≥ 0";
  }
  for (const auto& [name, w] : reward_weights) {
    if (!std::isfinite(w)) return "trainer: reward weight " + name + " is not finite";
    if (name == "disc" && !gail.enabled) return "trainer: reward weight \"disc\" needs gail.enabled";
  }
  if (gail.enabled && !reward_weights.count("disc"))
    return "trainer: gail.enabled needs a reward weight for \"disc\"";
  return std::nullopt;
}

double LogRow::at(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return values[i];
  EXO_DEMAND(false, "log row has no column " + name);
  return 0;
}

std::string format_progress(const Progress& p, const LogRow& row) {
  char b[256];
  double ep = std::nan("");
  for (size_t i = 0; i < row.names.size(); ++i)
    if (row.names[i] == "rollout/ep_rew_mean") ep = row.values[i];
  std::snprintf(b, sizeof b, "it %lld | %lld/%lld steps (%.1f %%) | %.0f steps/s | elapsed %s | ETA %s | ep_rew_mean %.4g",
                static_cast<long long>(p.iteration), static_cast<long long>(p.steps),
                static_cast<long long>(p.total_steps), 100.0 * p.steps / std::max<std::int64_t>(1, p.total_steps),
                p.steps_per_s, hms(p.elapsed_s).c_str(), hms(p.eta_s).c_str(), ep);
  return b;
}

Trainer::Trainer(const TrainerOptions& options, VecEnv& env, const ExpertData* expert)
    : options_(options),
      env_(env),
      expert_(expert),
      policy_([&] {
        if (auto e = options.validate()) throw InputError("trainer options", *e);
        const PolicyOptions p = resolved_policy(options, env);
        if (auto e = p.validate()) throw InputError("trainer options", *e);
        if (p.observation_size != env.observation_size() || p.action_size != env.action_size())
          throw InputError("trainer options", "policy sizes differ from the environment's");
        return p;
      }()),
      obs_norm_(env.observation_size()),
      disc_norm_(env.observation_size()),
      action_rng_(derive_seed(options.seed, "actions")),
      shuffle_rng_(derive_seed(options.seed, "minibatches")),
      disc_rng_(derive_seed(options.seed, "discriminator")),
      pool_(options.threads) {
  Rng init_rng(derive_seed(options.seed, "policy_init"));
  params_.resize(policy_.num_params());
  policy_.init(params_.data(), init_rng);
  adam_.reset(policy_.num_params());
  if (options.gail.enabled) {
    if (!expert || expert->observations.cols() == 0 || expert->observations.rows() != env.observation_size())
      throw InputError("trainer", "GAIL needs expert observations of the environment's observation size");
    if (options.gail.discriminator.input != DiscriminatorInput::kState &&
        expert->next_observations.cols() != expert->observations.cols())
      throw InputError("trainer", "D(s') and D(s, s') need expert next_observations matching the observations");
    disc_.emplace(env.observation_size(), options.gail.discriminator);
    Rng disc_init(derive_seed(options.seed, "discriminator_init"));
    disc_params_.resize(disc_->num_params());
    disc_->init(disc_params_.data(), disc_init);
    disc_adam_.reset(disc_->num_params());
  }
  /* reward mixing: weights by term name */
  const auto& names = env.reward_term_names();
  use_env_reward_ = options.reward_weights.empty();
  for (const auto& [name, w] : options.reward_weights) {
    int idx = -1;
    if (name != "disc") {
      for (size_t j = 0; j < names.size(); ++j)
        if (names[j] == name) idx = static_cast<int>(j);
      if (idx < 0) throw InputError("trainer reward_weights", "unknown reward term \"" + name + "\"");
    }
    term_index_.push_back(idx);
    term_weight_.push_back(w);
  }
  ep_return_.assign(env.size(), 0.0);
  ep_opt_return_.assign(env.size(), 0.0);
  running_returns_.setZero(env.size());
  ep_length_.assign(env.size(), 0);
  buf_.resize(options.ppo.n_steps, env.size(), env.observation_size(), env.action_size());
  /* fixed log columns */
  auto& c = row_.names;
  c = {"time/iterations", "time/total_timesteps", "time/fps", "time/elapsed_s", "time/sim_s", "time/inference_s",
       "time/disc_s", "time/ppo_s", "rollout/ep_rew_mean",
       "rollout/ep_env_rew_mean", "rollout/ep_len_mean", "rollout/episodes", "rollout/reward_mean"};
  if (options.normalize_rewards) c.push_back("rollout/reward_scale");
  for (const auto& n : names) c.push_back("rollout/r_" + n);
  if (disc_) c.push_back("rollout/r_disc");
  for (const char* n : {"train/learning_rate", "train/loss", "train/policy_gradient_loss", "train/value_loss",
                        "train/entropy_loss", "train/approx_kl", "train/clip_fraction", "train/explained_variance",
                        "train/std", "train/grad_norm", "train/n_updates", "train/stopped_early"})
    c.push_back(n);
  if (disc_)
    for (const char* n : {"disc/loss", "disc/bce", "disc/penalty", "disc/accuracy_expert", "disc/accuracy_policy",
                          "disc/d_expert", "disc/d_policy", "disc/grad_norm", "disc/updates"})
      c.push_back(n);
  row_.values.assign(c.size(), 0.0);
}



Eigen::MatrixXd Trainer::act_deterministic(const Eigen::MatrixXd& raw_obs) const {
  Eigen::MatrixXf x;
  if (options_.normalize_observations)
    obs_norm_.normalize<float>(raw_obs, x);
  else
    x = raw_obs.cast<float>();
  return policy_.mean_action(params_.data(), x, net_ws_).cast<double>();
}

void Trainer::collect_rollout() {
  const int T = options_.ppo.n_steps, N = env_.size(), n = env_.observation_size(), a = env_.action_size();
  const int K = static_cast<int>(env_.reward_term_names().size());
  raw_obs_.resize(n, T * N);
  raw_next_obs_.resize(n, T * N);
  terms_.resize(K, T * N);
  env_rewards_.resize(T * N);
  Eigen::MatrixXf x, mean(a, N), value(1, N), act(a, N);
  Eigen::MatrixXd actions(a, N);
  const Eigen::VectorXf log_std = policy_.log_std(params_.data());
  const Eigen::VectorXf sigma = log_std.array().exp();
  auto normalize = [&](const Eigen::MatrixXd& raw, Eigen::MatrixXf& out) {
    if (options_.normalize_observations)
      obs_norm_.normalize<float>(raw, out);
    else
      out = raw.cast<float>();
  };
  for (int t = 0; t < T; ++t) {
    const Eigen::MatrixXd obs = env_.observations();
    if (options_.normalize_observations) obs_norm_.update(obs);
    normalize(obs, x);
    /* the actor and the critic at once, one on each worker, each over all environments (Mlp::forward reads the
       weights once for ≤ 8 columns) */
    pool_.run(2, [&](int k) {
      if (k == 0)
        mean = policy_.mean_action(params_.data(), x, net_ws_);
      else
        value = policy_.value(params_.data(), x, net_ws_);
    });
    for (int e = 0; e < N; ++e)
      for (int j = 0; j < a; ++j) act(j, e) = mean(j, e) + sigma[j] * static_cast<float>(action_rng_.normal());
    actions = act.cast<double>();
    const auto sim_t0 = std::chrono::steady_clock::now();
    const VecStep& s = env_.step(actions);
    phase_s_.sim += std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_t0).count();
    const Eigen::Matrix<float, 1, Eigen::Dynamic> logp = gaussian_log_prob<float>(act, mean, log_std);
    const int base = t * N;
    buf_.obs.middleCols(base, N) = x;
    buf_.actions.middleCols(base, N) = act;
    raw_obs_.middleCols(base, N) = obs;
    std::vector<int> truncated_cols;
    for (int e = 0; e < N; ++e) {
      const int i = base + e;
      buf_.log_probs[i] = logp[e];
      buf_.values[i] = value(0, e);
      buf_.terminated[i] = s.terminated[e];
      buf_.truncated[i] = s.truncated[e];
      buf_.bootstrap_values[i] = 0.0;
      const bool done = s.terminated[e] || s.truncated[e];
      if (done)
        raw_next_obs_.col(i) = s.final_observations.col(e);
      else
        raw_next_obs_.col(i) = env_.observations().col(e);
      terms_.col(i) = s.reward_terms.col(e);
      env_rewards_[i] = s.rewards[e];
      ep_return_[e] += s.rewards[e];
      ++ep_length_[e];
      if (s.truncated[e]) truncated_cols.push_back(e);
      if (done) {
        window_returns_.push_back(ep_return_[e]);
        window_lengths_.push_back(static_cast<double>(ep_length_[e]));
        while (static_cast<int>(window_returns_.size()) > options_.episode_window) {
          window_returns_.pop_front();
          window_lengths_.pop_front();
        }
        ep_return_[e] = 0;
        ep_length_[e] = 0;
        ++episodes_done_;
      }
    }
    /* time-limit truncation: bootstrap from V(final observation) */
    if (!truncated_cols.empty()) {
      Eigen::MatrixXd fin(n, truncated_cols.size());
      for (size_t k = 0; k < truncated_cols.size(); ++k) fin.col(k) = s.final_observations.col(truncated_cols[k]);
      Eigen::MatrixXf xf;
      normalize(fin, xf);
      const Eigen::MatrixXf v = policy_.value(params_.data(), xf, net_ws_);
      for (size_t k = 0; k < truncated_cols.size(); ++k) buf_.bootstrap_values[base + truncated_cols[k]] = v(0, k);
    }
  }
  normalize(env_.observations(), x);
  const Eigen::MatrixXf last = policy_.value(params_.data(), x, net_ws_);
  for (int e = 0; e < N; ++e) buf_.last_values[e] = last(0, e);
}

DiscriminatorStats Trainer::fit_discriminator() {
  DiscriminatorOptions o = options_.gail.discriminator;
  if (iteration_ < options_.gail.warmup_iterations) o.updates_per_iteration = options_.gail.warmup_updates;
  Discriminator<float> d(env_.observation_size(), o);  // same network, possibly another step count
  return update_discriminator(d, disc_params_, disc_adam_, disc_norm_, *expert_, raw_obs_, raw_next_obs_, disc_rng_,
                              disc_ws_);
}

void Trainer::relabel_rewards() {
  const int m = buf_.size();
  if (disc_) {
    Eigen::MatrixXf in;
    disc_->make_input(disc_norm_, raw_obs_, raw_next_obs_, in);
    disc_rewards_ = disc_->reward(disc_params_.data(), in, disc_ws_);
  }
  if (use_env_reward_) {
    buf_.rewards = env_rewards_;
  } else {
    buf_.rewards.setZero(m);
    for (size_t k = 0; k < term_index_.size(); ++k) {
      if (term_index_[k] < 0)
        buf_.rewards += term_weight_[k] * disc_rewards_;
      else
        buf_.rewards += term_weight_[k] * terms_.row(term_index_[k]).transpose();
    }
  }
  mixed_reward_mean_ = buf_.rewards.mean();
  /* episode returns of the reward optimised (before any normalisation), completed in the order collect_rollout()
   * completes them, so window_opt_returns_ pairs with window_lengths_ */
  const int N = env_.size();
  for (int i = 0; i < m; ++i) {
    const int e = i % N;
    ep_opt_return_[e] += buf_.rewards[i];
    if (buf_.terminated[i] || buf_.truncated[i]) {
      window_opt_returns_.push_back(ep_opt_return_[e]);
      while (static_cast<int>(window_opt_returns_.size()) > options_.episode_window) window_opt_returns_.pop_front();
      ep_opt_return_[e] = 0;
    }
  }
  if (options_.normalize_rewards)
    scale_rewards(options_.ppo.gamma, options_.reward_clip, buf_, running_returns_, return_norm_);
}

bool is_timing_column(const std::string& name) { return exo::is_timing_column(name); }

const LogRow& Trainer::iterate() {
  using Clock = std::chrono::steady_clock;
  auto seconds_since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  const auto t0 = Clock::now();
  phase_s_ = {};
  collect_rollout();
  phase_s_.inference = seconds_since(t0) - phase_s_.sim;  // the rest of the rollout: normaliser, actor, critic
  DiscriminatorStats ds;
  const bool gail = disc_.has_value();
  auto t = Clock::now();
  if (gail && options_.gail.loop_order == LoopOrder::kDiscriminatorFirst) ds = fit_discriminator();
  relabel_rewards();  // the discriminator's reward for every sample, and the mixing of the terms
  phase_s_.disc = seconds_since(t);
  t = Clock::now();
  compute_gae(options_.ppo.gamma, options_.ppo.gae_lambda, buf_);
  double lr = options_.ppo.learning_rate;
  if (options_.ppo.anneal_lr)
    lr *= std::max(0.0, 1.0 - static_cast<double>(steps_) / static_cast<double>(options_.total_steps));
  const PpoStats ps = update_ppo(policy_, params_, adam_, buf_, options_.ppo, lr, shuffle_rng_, pool_, ppo_ws_);
  phase_s_.ppo = seconds_since(t);
  t = Clock::now();
  if (gail && options_.gail.loop_order == LoopOrder::kPolicyFirst) ds = fit_discriminator();
  phase_s_.disc += seconds_since(t);
  ++iteration_;
  steps_ += buf_.size();
  gradient_steps_ += ps.gradient_steps;
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  elapsed_s_ += dt;
  last_steps_per_s_ = dt > 0 ? buf_.size() / dt : 0.0;
  fill_row(ps, gail ? &ds : nullptr, dt);
  return row_;
}

void Trainer::fill_row(const PpoStats& ps, const DiscriminatorStats* ds, double) {
  auto mean = [](const std::deque<double>& d) {
    if (d.empty()) return std::nan("");
    double s = 0;
    for (double v : d) s += v;
    return s / d.size();
  };
  std::vector<double>& v = row_.values;
  v.clear();
  v.insert(v.end(), {static_cast<double>(iteration_), static_cast<double>(steps_), last_steps_per_s_, elapsed_s_,
                     phase_s_.sim, phase_s_.inference, phase_s_.disc, phase_s_.ppo, mean(window_opt_returns_), mean(window_returns_), mean(window_lengths_),
                     static_cast<double>(episodes_done_),
                     mixed_reward_mean_});
  if (options_.normalize_rewards) v.push_back(1.0 / std::sqrt(return_norm_.var[0] + 1e-8));
  for (int k = 0; k < terms_.rows(); ++k) v.push_back(terms_.row(k).mean());
  if (ds) v.push_back(disc_rewards_.mean());
  v.insert(v.end(), {ps.learning_rate, ps.loss, ps.policy_loss, ps.value_loss, -ps.entropy, ps.approx_kl,
                     ps.clip_fraction, ps.explained_variance, ps.std_mean, ps.grad_norm,
                     static_cast<double>(gradient_steps_), ps.stopped_early ? 1.0 : 0.0});
  if (ds) {
    const DiscriminatorLoss& l = ds->loss;
    v.insert(v.end(), {l.loss, l.bce, l.penalty, l.accuracy_expert, l.accuracy_policy, l.d_expert, l.d_policy,
                       l.grad_norm, static_cast<double>(ds->updates)});
  }
  EXO_DEMAND(v.size() == row_.names.size(), "trainer: log row and columns differ");
}

Progress Trainer::progress() const {
  Progress p;
  p.iteration = iteration_;
  p.steps = steps_;
  p.total_steps = options_.total_steps;
  p.elapsed_s = elapsed_s_;
  p.steps_per_s = last_steps_per_s_;
  p.eta_s = last_steps_per_s_ > 0 ? std::max<std::int64_t>(0, options_.total_steps - steps_) / last_steps_per_s_
                                  : std::nan("");
  return p;
}

void Trainer::train(const std::function<bool(const Progress&, const LogRow&)>& on_iteration) {
  while (!finished()) {
    const LogRow& row = iterate();
    if (on_iteration && !on_iteration(progress(), row)) return;
  }
}



}  // namespace exo::rl

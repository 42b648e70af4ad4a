#include "rl/env.h"


#include "core/bits.h"
#include "core/error.h"
#include "core/rng.h"

namespace exo::rl {

VecEnv::VecEnv(std::vector<std::unique_ptr<Env>> envs, std::uint64_t seed, int threads)
    : envs_(std::move(envs)), seed_(seed), pool_(std::max(1, threads)) {
  EXO_DEMAND(!envs_.empty(), "vec env: needs at least one environment");
  obs_size_ = envs_[0]->observation_size();
  act_size_ = envs_[0]->action_size();
  term_names_ = envs_[0]->reward_term_names();
  for (const auto& e : envs_)
    EXO_DEMAND(e->observation_size() == obs_size_ && e->action_size() == act_size_ &&
                   e->reward_term_names() == term_names_,
               "vec env: environments differ in their sizes or reward terms");
  const int n = size();
  obs_.setZero(obs_size_, n);
  episodes_.assign(n, 0);
  step_.final_observations.setZero(obs_size_, n);
  step_.rewards.setZero(n);
  step_.reward_terms.setZero(static_cast<int>(term_names_.size()), n);
  step_.terminated.assign(n, 0);
  step_.truncated.assign(n, 0);
  reset();
}

std::uint64_t VecEnv::episode_seed(int e, std::int64_t k) const {
  return derive_seed(seed_, "env/" + std::to_string(e) + "/episode/" + std::to_string(k));
}

void VecEnv::reset() {
  pool_.run(size(), [&](int e) {
    episodes_[e] = 0;
    const std::vector<double> o = envs_[e]->reset(episode_seed(e, episodes_[e]++));
    EXO_DEMAND(static_cast<int>(o.size()) == obs_size_, "vec env: reset returned the wrong observation size");
    obs_.col(e) = Eigen::Map<const Eigen::VectorXd>(o.data(), obs_size_);
  });
}

const VecStep& VecEnv::step(const Eigen::MatrixXd& actions) {
  EXO_DEMAND(actions.rows() == act_size_ && actions.cols() == size(), "vec env: actions have the wrong size");
  const int k = static_cast<int>(term_names_.size());
  pool_.run(size(), [&](int e) {
    const Eigen::VectorXd a = actions.col(e);
    StepResult r = envs_[e]->step(std::span<const double>(a.data(), a.size()));
    EXO_DEMAND(static_cast<int>(r.observation.size()) == obs_size_, "vec env: step returned the wrong observation size");
    EXO_DEMAND(static_cast<int>(r.info.reward_terms.size()) == k, "vec env: step returned the wrong number of terms");
    step_.rewards[e] = r.reward;
    for (int j = 0; j < k; ++j) step_.reward_terms(j, e) = r.info.reward_terms[j];
    step_.terminated[e] = r.terminated;
    step_.truncated[e] = r.truncated && !r.terminated;
    const auto o = Eigen::Map<const Eigen::VectorXd>(r.observation.data(), obs_size_);
    if (r.terminated || r.truncated) {
      step_.final_observations.col(e) = o;
      const std::vector<double> first = envs_[e]->reset(episode_seed(e, episodes_[e]++));
      obs_.col(e) = Eigen::Map<const Eigen::VectorXd>(first.data(), obs_size_);
    } else {
      obs_.col(e) = o;
    }
  });
  return step_;
}

VecEnvState VecEnv::snapshot() const {
  VecEnvState s;
  s.observations = obs_;
  s.episodes = episodes_;
  for (const auto& e : envs_) s.env_states.push_back(e->snapshot_state().value_or(std::vector<double>{}));
  return s;
}

bool VecEnv::exact_resume_supported() const {
  for (const auto& e : envs_)
    if (!e->snapshot_state()) return false;
  return true;
}

void VecEnv::restore(const VecEnvState& s) {
  EXO_DEMAND(s.observations.rows() == obs_size_ && s.observations.cols() == size() &&
                 static_cast<int>(s.episodes.size()) == size() && static_cast<int>(s.env_states.size()) == size(),
             "vec env restore: state has the wrong size");
  episodes_ = s.episodes;
  obs_ = s.observations;
  for (int e = 0; e < size(); ++e) {
    if (envs_[e]->snapshot_state() && !s.env_states[e].empty()) {
      try {
        envs_[e]->restore_state(s.env_states[e]);
      } catch (const InputError& err) {
        throw InputError("venv/env_state/" + std::to_string(e), err.what());
      }
      /* the saved observation is the one the restored state gives, bit for bit */
      if (const auto o = envs_[e]->current_observation()) {
        for (int j = 0; j < obs_size_; ++j)
          if (!same_bits((*o)[static_cast<std::size_t>(j)], s.observations(j, e)))
            throw InputError("venv/observations",
                             "environment " + std::to_string(e) + ", entry " + std::to_string(j) + ": saved " +
                                 std::to_string(s.observations(j, e)) + ", but its restored state gives " +
                                 std::to_string((*o)[static_cast<std::size_t>(j)]));
      }
    } else {
      const std::vector<double> first = envs_[e]->reset(episode_seed(e, episodes_[e]++));
      obs_.col(e) = Eigen::Map<const Eigen::VectorXd>(first.data(), obs_size_);
    }
  }
}

}  // namespace exo::rl

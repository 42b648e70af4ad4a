#include "rl/config.h"

#include <initializer_list>
#include <string_view>

#include "core/error.h"

namespace exo::rl {

namespace {

void only_keys(const Node& n, std::initializer_list<std::string_view> allowed) {
  check_keys(n, std::vector<std::string>(allowed.begin(), allowed.end()));
}

void read(const Node& n, std::string_view key, double& v) {
  if (const Node* c = n.find(key)) v = c->as_double();
}
void read(const Node& n, std::string_view key, int& v) {
  if (const Node* c = n.find(key)) {
    const std::int64_t x = c->as_int();
    if (x < -2147483647 || x > 2147483647) c->fail("expected a 32-bit integer, got " + c->describe());
    v = static_cast<int>(x);
  }
}
void read(const Node& n, std::string_view key, std::int64_t& v) {
  if (const Node* c = n.find(key)) v = c->as_int();
}
void read(const Node& n, std::string_view key, bool& v) {
  if (const Node* c = n.find(key)) v = c->as_bool();
}
void read(const Node& n, std::string_view key, std::vector<int>& v) {
  if (const Node* c = n.find(key)) {
    if (!c->is_sequence()) c->fail("expected a sequence of layer widths, got " + c->describe());
    v.clear();
    for (const Node& item : c->items()) {
      const std::int64_t w = item.as_int();
      if (w < 1 || w > 65536) item.fail("expected a layer width in [1, 65536], got " + item.describe());
      v.push_back(static_cast<int>(w));
    }
  }
}
void read(const Node& n, std::string_view key, Activation& v) {
  if (const Node* c = n.find(key)) {
    const std::string& s = c->as_string();
    if (s == "tanh")
      v = Activation::kTanh;
    else if (s == "relu")
      v = Activation::kRelu;
    else
      c->fail("expected tanh or relu, got " + c->describe());
  }
}

/* validate() messages become InputErrors at the section's position */
void check(const Node& n, const std::optional<std::string>& err) {
  if (err) {
    if (n.is_null()) throw InputError("training options", *err);
    n.fail(*err);
  }
}

}  // namespace

TrainerOptions make_trainer_options(const Node& node) {
  TrainerOptions o;
  only_keys(node, {"seed", "total_steps", "threads", "normalize_observations", "normalize_rewards", "reward_clip",
                   "episode_window", "policy", "ppo", "gail", "reward_weights"});
  if (const Node* c = node.find("seed")) {
    const std::int64_t s = c->as_int();
    if (s < 0) c->fail("expected a seed ≥ 0, got " + c->describe());
    o.seed = static_cast<std::uint64_t>(s);
  }
  read(node, "total_steps", o.total_steps);
  read(node, "threads", o.threads);
  read(node, "normalize_observations", o.normalize_observations);
  read(node, "normalize_rewards", o.normalize_rewards);
  read(node, "reward_clip", o.reward_clip);
  read(node, "episode_window", o.episode_window);
  if (const Node* p = node.find("policy")) {
    only_keys(*p, {"actor_hidden", "critic_hidden", "activation", "initial_std"});
    read(*p, "actor_hidden", o.policy.actor_hidden);
    read(*p, "critic_hidden", o.policy.critic_hidden);
    read(*p, "activation", o.policy.activation);
    read(*p, "initial_std", o.policy.initial_std);
    if (!(o.policy.initial_std > 0)) p->at("initial_std").fail("expected initial_std > 0");
  }
  if (const Node* p = node.find("ppo")) {
    only_keys(*p, {"learning_rate", "anneal_lr", "n_steps", "n_epochs", "minibatch_size", "gamma", "gae_lambda",
                   "clip_range", "clip_range_vf", "ent_coef", "vf_coef", "target_kl", "normalize_advantage",
                   "max_grad_norm", "clip_per_network", "adam_eps"});
    PpoOptions& q = o.ppo;
    read(*p, "learning_rate", q.learning_rate);
    read(*p, "anneal_lr", q.anneal_lr);
    read(*p, "n_steps", q.n_steps);
    read(*p, "n_epochs", q.n_epochs);
    read(*p, "minibatch_size", q.minibatch_size);
    read(*p, "gamma", q.gamma);
    read(*p, "gae_lambda", q.gae_lambda);
    read(*p, "clip_range", q.clip_range);
    read(*p, "clip_range_vf", q.clip_range_vf);
    read(*p, "ent_coef", q.ent_coef);
    read(*p, "vf_coef", q.vf_coef);
    read(*p, "target_kl", q.target_kl);
    read(*p, "normalize_advantage", q.normalize_advantage);
    read(*p, "max_grad_norm", q.adam.max_grad_norm);
    read(*p, "clip_per_network", q.clip_per_network);
    read(*p, "adam_eps", q.adam.eps);
    check(*p, q.validate());
  }
  if (const Node* g = node.find("gail")) {
    only_keys(*g, {"enabled", "loop_order", "warmup_iterations", "warmup_updates", "discriminator"});
    read(*g, "enabled", o.gail.enabled);
    if (const Node* c = g->find("loop_order")) {
      const std::string& s = c->as_string();
      if (s == "discriminator_first")
        o.gail.loop_order = LoopOrder::kDiscriminatorFirst;
      else if (s == "policy_first")
        o.gail.loop_order = LoopOrder::kPolicyFirst;
      else
        c->fail("expected discriminator_first or policy_first, got " + c->describe());
    }
    read(*g, "warmup_iterations", o.gail.warmup_iterations);
    read(*g, "warmup_updates", o.gail.warmup_updates);
    if (const Node* d = g->find("discriminator")) {
      only_keys(*d, {"input", "hidden", "activation", "penalty", "penalty_weight", "learning_rate",
                     "batch_size", "updates_per_iteration", "reward_epsilon"});
      DiscriminatorOptions& q = o.gail.discriminator;
      if (const Node* c = d->find("input")) {
        bool known = false;
        for (DiscriminatorInput k :
             {DiscriminatorInput::kNextState, DiscriminatorInput::kState, DiscriminatorInput::kTransition})
          if (c->as_string() == to_string(k)) q.input = k, known = true;
        if (!known) c->fail("expected next_state, state or transition, got " + c->describe());
      }
      read(*d, "hidden", q.hidden);
      read(*d, "activation", q.activation);
      if (const Node* c = d->find("penalty")) {
        const std::string& s = c->as_string();
        if (s == "wgan_gp")
          q.penalty = GradientPenalty::kWganGp;
        else if (s == "r1")
          q.penalty = GradientPenalty::kR1;
        else if (s == "none")
          q.penalty = GradientPenalty::kNone;
        else
          c->fail("expected wgan_gp, r1 or none, got " + c->describe());
      }
      read(*d, "penalty_weight", q.penalty_weight);
      read(*d, "learning_rate", q.learning_rate);
      read(*d, "batch_size", q.batch_size);
      read(*d, "updates_per_iteration", q.updates_per_iteration);
      read(*d, "reward_epsilon", q.reward_epsilon);
      check(*d, q.validate());
    }
  }
  if (const Node* w = node.find("reward_weights")) {
    if (!w->is_map()) w->fail("expected a map of reward term name → weight, got " + w->describe());
    for (const auto& e : w->entries()) o.reward_weights[e.key] = e.value.as_double();
  }
  check(node, o.validate());
  return o;
}

}  // namespace exo::rl

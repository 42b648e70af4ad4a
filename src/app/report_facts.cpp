#include "app/report_facts.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "io/csv_log.h"
#include "rl/discriminator.h"
#include "rl/ppo.h"
#include "stage/spec.h"
#include "study/subject.h"
#include "study/training.h"

namespace exo::app {

namespace fs = std::filesystem;

namespace {

bool has_column(const Table& log, const std::string& name) {
  return std::find(log.columns.begin(), log.columns.end(), name) != log.columns.end();
}

bool has_column_starting(const Table& log, const std::string& prefix) {
  return std::any_of(log.columns.begin(), log.columns.end(),
                     [&](const std::string& c) { return c.rfind(prefix, 0) == 0; });
}

/* the first row's value of `column` (the first iteration's), an InputError naming the log when absent */
double first_value(const Table& log, const std::string& column, const std::string& path) {
  const auto it = std::find(log.columns.begin(), log.columns.end(), column);
  if (it == log.columns.end() || log.rows.empty())
    throw InputError(path, "expected a training log with a column " + column + " and at least one row");
  return log.rows.front()[static_cast<std::size_t>(it - log.columns.begin())];
}

/* the declared input whose file name is `file_name`, resolved; "" when the stage reads none */
std::string optional_input(const pipeline::StageContext& ctx, const std::string& file_name) {
  for (const std::string& written : ctx.spec().inputs)
    if (fs::path(written).filename() == file_name) return ctx.input(written);
  return "";
}

report::TrainingFacts training_facts(const pipeline::StageContext& ctx) {
  const Node& t = ctx.section("training");
  const std::string log_path = optional_input(ctx, "log.csv");
  /* sweep_best trains with the sweep's weights: the log says whether they had a discriminator */
  Node stand_in = Node::make_map({}, "");
  if (study::uses_sweep_best(t)) {
    if (log_path.empty())
      study::reward_node(t)->fail(std::string(study::kSweepBest) +
                                  ": the report stage reads the discriminator's presence from the train stage's "
                                  "log.csv, which stage " + ctx.spec().name + " does not read");
    stand_in.set("disc", number_node(1));
  }
  const study::TrainingConfig c = study::make_training_config(t, ctx.seed(), stand_in.size() ? &stand_in : nullptr);
  report::TrainingFacts f;
  f.n_steps = c.trainer.ppo.n_steps;
  f.envs = c.envs;
  f.epochs = c.trainer.ppo.n_epochs;
  f.normalize_rewards = c.trainer.normalize_rewards;
  f.discriminator = c.trainer.gail.enabled;
  f.discriminator_input = rl::to_string(c.trainer.gail.discriminator.input);
  f.training_seed = c.training_seed;
  const rl::PpoOptions sb3;  // rl's PPO defaults are SB3's
  f.reference_n_steps = sb3.n_steps;
  f.reference_epochs = sb3.n_epochs;
  f.reference_discriminator_input = rl::to_string(rl::DiscriminatorInput::kState);
  f.source = "the report stage's training section";
  if (log_path.empty()) return f;
  const Table log = io::read_csv_log(log_path);
  const double steps = first_value(log, "time/total_timesteps", log_path) / first_value(log, "time/iterations", log_path);
  if (steps != static_cast<double>(f.n_steps * f.envs))
    throw InputError(log_path, "the first iteration took " + std::to_string(steps) + " steps, but the training "
                     "section gives n_steps × envs = " + std::to_string(f.n_steps) + " × " + std::to_string(f.envs) +
                     ": the log is not this config's training");
  f.discriminator = has_column_starting(log, "disc/");
  f.normalize_rewards = has_column(log, "rollout/reward_scale");
  f.source = "the report stage's training section, with the discriminator's presence and the reward "
             "normalisation taken from the train stage's log.csv (its steps per iteration checked)";
  return f;
}

report::ModelFacts model_facts(const pipeline::StageContext& ctx) {
  const model::ModelSpec spec = study::load_model(ctx.root(), ctx.base_dir());
  report::ModelFacts f;
  f.name = spec.name;
  for (const model::Coordinate& c : spec.coordinates) f.coordinates.push_back(c.name);
  /* every joint kind a ModelSpec has moves in the x–y plane; a kind added later must say so here */
  f.planar = std::all_of(spec.joints.begin(), spec.joints.end(), [](const model::Joint& j) {
    return j.type == model::JointType::kPlanar || j.type == model::JointType::kPin || j.type == model::JointType::kWeld;
  });
  return f;
}

}  // namespace

report::RunFacts read_run_facts(const pipeline::StageContext& ctx) {
  report::RunFacts f;
  if (stage::declaring_item(ctx.spec(), "training") != std::string::npos) f.training = training_facts(ctx);
  if (stage::declaring_item(ctx.spec(), "model") != std::string::npos) f.model = model_facts(ctx);
  /* the repository's folder as seen from a report under a folder named reports (reports/<profile>/ → "../../",
     reports/paper/seeds/gail/seed-1/ → five levels): from the report's own layout only, never from where the run
     folders or the config lie, so the same run gives the same bytes in any clone or folder */
  const fs::path report = fs::path(ctx.config().reports_dir).lexically_normal();
  std::vector<std::string> parts;
  for (const fs::path& p : report)
    if (!p.empty() && p != "/") parts.push_back(p.string());
  const auto at = std::find(parts.rbegin(), parts.rend(), std::string("reports"));
  if (at != parts.rend()) {
    const auto below = static_cast<int>(at - parts.rbegin());
    for (int i = 0; i <= below; ++i) f.docs_root += "../";
  }
  return f;
}

}  // namespace exo::app

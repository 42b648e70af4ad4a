#include "app/stages.h"

#include "app/runs.h"
#include "report/report.h"
#include "study/config_rules.h"
#include "study/stages.h"

namespace exo::app {

const std::vector<Stage>& stages() {
  static const std::vector<Stage> all = {
      {"exo-tune", study::check_tune, study::run_tune, nullptr},
      {"exo-expert", study::check_expert, study::run_expert, nullptr},
      {"exo-sweep", study::check_sweep, nullptr, run_sweep},
      {"exo-train", study::check_train, study::run_train, nullptr},
      {"exo-evaluate", study::check_evaluate, study::run_evaluate, nullptr},
      {"exo-tune-pd", study::check_tune_pd, study::run_tune_pd, nullptr},
      {"exo-robustness", study::check_robustness, study::run_robustness, nullptr},
      {"exo-metrics", study::check_metrics, study::run_metrics, nullptr},
      {"exo-render", study::check_render,
       [](pipeline::StageContext& ctx) { study::run_render(ctx, report::check_sweep); }, nullptr},
      {"exo-report", nullptr, run_report, nullptr},
  };
  return all;
}

const Stage* find_stage(std::string_view cmd) {
  for (const Stage& s : stages())
    if (s.cmd == cmd) return &s;
  return nullptr;
}

void check_config(const Node& root, const std::string& base_dir) {
  const Node* declared = root.find("stages");
  if (declared == nullptr || !declared->is_map()) return;
  study::ConfigCheck checker(root, base_dir);
  checker.positioned([&] {
    for (const Node::Entry& e : declared->entries()) {
      const stage::Declaration d{stage::read_spec(e), &e.value};
      const Stage* s = find_stage(d.spec.cmd);
      if (s != nullptr && s->check != nullptr) s->check(checker, d);
    }
  });
}

pipeline::LoadOptions load_options() {
  pipeline::LoadOptions o;
  o.check = check_config;
  o.sections = study::config_section_rules;
  return o;
}

int stage_main(int argc, char** argv, std::string_view cmd) {
  const Stage* s = find_stage(cmd);
  EXO_DEMAND(s != nullptr, "no stage registry entry for " + std::string(cmd));
  pipeline::LoadOptions load = load_options();
  load.check = nullptr;
  if (s->farmed_run == nullptr) return pipeline::run_stage_main(argc, argv, s->run, pipeline::StageRole::kLeader, load);
  farm::World world(argc, argv);
  const int rc = pipeline::run_stage_main(
      argc, argv, [&](pipeline::StageContext& ctx) { s->farmed_run(ctx, world); },
      world.rank() == 0 ? pipeline::StageRole::kLeader : pipeline::StageRole::kFollower, load);
  /* a rank that ends in error takes the others with it (they may be waiting for it) */
  if (rc != 0 && world.mpi()) world.abort(rc);
  return rc;
}

}  // namespace exo::app

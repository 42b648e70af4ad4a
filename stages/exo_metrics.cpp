// exo-metrics: every condition of the evaluation (rollouts.h5) against the healthy reference — MSE, MAE and the
// dissimilarity under the time, gait-cycle and DTW alignments, plus gait measures — into metrics.h5 and
// metrics.json (study::compare_rollouts; definitions in src/metrics/comparison.h and docs/metrics.md).
#include <cmath>

#include "io/atomic_file.h"
#include "io/json.h"
#include "pipeline/stage.h"
#include "study/comparison.h"
#include "study/subject.h"

int main(int argc, char** argv) {
  using namespace exo;
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    study::MetricsOptions o = study::make_metrics_options(ctx.section("metrics"));
    o.exo_torque_limit = study::load_sim_options(ctx.config().root).exo_torque_limit;
    const Node json = study::compare_rollouts(study::load_model(ctx.config().root, ctx.config().base_dir),
                                              ctx.input_named("rollouts.h5"), o, ctx.output("metrics.h5"),
                                              ctx.provenance(), ctx.stop_callback());
    io::write_file_atomic(ctx.output("metrics.json"), io::to_json(json, 2) + "\n");
    /* the one-line summary: Table 1's corrected vs pathological */
    const std::string alignment = metrics::to_string(o.table_alignment);
    const Node* t = json.find_path("comparison." + alignment);
    std::string line = "Table 1 (" + alignment + ")";
    for (const char* c : {"pathological", "corrected"}) {
      const Node* m = t ? t->find_path(std::string(c) + ".mse.mean") : nullptr;
      const Node* d = t ? t->find_path(std::string(c) + ".dissimilarity.mean") : nullptr;
      if (m && d) {
        line += std::string(", ") + c + " MSE " + m->text() + " dissimilarity " + d->text();
        ctx.add_figure(std::string(c) + "_mse", m->is_number() ? m->as_double() : NAN);
        ctx.add_figure(std::string(c) + "_dissimilarity", d->is_number() ? d->as_double() : NAN);
      }
    }
    ctx.set_summary_line(line);
  });
}

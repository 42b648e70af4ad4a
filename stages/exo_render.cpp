// exo-render: the render stage — Figure 1, Figure 2 and the training curves from the evaluation's rollouts.h5
// (/healthy, /pathological, /corrected) and, when the stage reads one, the training log (log.csv) and the sweep
// figure from exo-sweep's sweep.json. The figures' definitions are in src/study/figures.h.
#include <filesystem>
#include <optional>

#include "io/atomic_file.h"
#include "io/json.h"
#include "pipeline/stage.h"
#include "report/report.h"
#include "study/figures.h"
#include "study/subject.h"

int main(int argc, char** argv) {
  using namespace exo;
  namespace fs = std::filesystem;
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    study::FigureOptions fo;
    study::read_render_options(ctx.section("render"), fo);
    std::vector<study::FigureCondition> conditions;
    std::optional<Node> sweep;
    for (const std::string& written : ctx.spec().inputs) {
      const std::string path = ctx.input(written);
      const std::string name = fs::path(written).filename().string();
      if (name == "log.csv") {
        fo.log_path = path;
      } else if (name == "sweep.json") {
        if (sweep) throw InputError(path, "a second sweep.json among the inputs of " + ctx.spec().name);
        /* the report's check of the whole shape, so the figure and the report refuse the same files */
        sweep = io::load_json_file(path);
        report::check_sweep(*sweep);
      } else if (fs::path(name).extension() == ".h5") {
        for (study::FigureCondition& c : study::load_conditions(path)) conditions.push_back(std::move(c));
      }
    }
    if (conditions.empty()) {
      throw InputError(ctx.config().file, "stage " + ctx.spec().name +
                                              " reads no trajectory file with /healthy, /pathological or "
                                              "/corrected episodes");
    }
    /* figures are made in a private folder of the run folder, then published as the declared outputs */
    const std::string work = ctx.dir() + "/.tmp-figures";
    fs::remove_all(work);
    io::make_dirs(work);
    fo.out_dir = work;
    const Node summary =
        study::make_figures(study::load_model(ctx.config().root, ctx.config().base_dir), std::move(conditions), fo);
    ctx.throw_if_stopped();
    if (sweep) ctx.add_figure("sweep", study::make_sweep_figure(*sweep, work));
    for (const std::string& out : ctx.spec().outputs) {
      const std::string made = work + "/" + out;
      if (!io::file_exists(made)) {
        std::string made_list;
        for (const std::string& f : study::figure_files()) made_list += (made_list.empty() ? "" : ", ") + f;
        throw InputError(ctx.config().file, "stage " + ctx.spec().name + " declares " + out +
                                                ", which the figures do not include (" + made_list +
                                                "; training_curves.* only with a log.csv input, sweep.* only with "
                                                "a sweep.json input)");
      }
      io::write_file_atomic(ctx.output(out), io::read_file(made));
    }
    fs::remove_all(work);
    ctx.add_figure("figures", summary);
    ctx.set_summary_line("figures in " + ctx.dir());
  });
}

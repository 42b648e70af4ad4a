// exo-render: the render stage — Figure 1, Figure 2 and the training curves from the evaluation's rollouts.h5
// (/healthy, /pathological, /corrected) and, when the stage reads one, the training log (log.csv). The figures'
// definitions are in stages/figures_common.h.
#include <filesystem>

#include "io/atomic_file.h"
#include "io/hdf5.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "pipeline/stage.h"
#include "stages/figures_common.h"
#include "stages/metrics_common.h"

int main(int argc, char** argv) {
  using namespace exo;
  namespace fs = std::filesystem;
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    const Node& cfg = ctx.section("render");
    const model::ModelSpec spec = model::make_model_spec(io::load_yaml_file(
        (fs::path(ctx.config().base_dir) / ctx.section("model").at("file").as_string()).string()));
    stages::FigureOptions fo;
    fo.skip_initial = cfg.get_double("skip_initial", 2.0);
    fo.frames = static_cast<int>(cfg.get_int("frames", 8));
    std::vector<stages::FigureCondition> conditions;
    for (const std::string& written : ctx.spec().inputs) {
      const std::string path = ctx.input(written);
      const std::string name = fs::path(written).filename().string();
      if (name == "log.csv") {
        fo.log_path = path;
      } else if (name.size() > 3 && name.substr(name.size() - 3) == ".h5") {
        const io::H5Reader reader(path);
        for (const char* c : stages::kConditions) {
          if (reader.exists(std::string("/") + c)) {
            conditions.push_back({c, path, io::read_trajectories(reader, path, std::string("/") + c)});
          }
        }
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
    const std::string summary = stages::make_figures(spec, std::move(conditions), fo);
    ctx.throw_if_stopped();
    for (const std::string& out : ctx.spec().outputs) {
      const std::string made = work + "/" + out;
      if (!io::file_exists(made)) {
        throw InputError(ctx.config().file, "stage " + ctx.spec().name + " declares " + out +
                                                ", which the figures do not include (figure1.png, figure2.png, "
                                                "figure2.svg, training_curves.png, training_curves.svg)");
      }
      io::write_file_atomic(ctx.output(out), io::read_file(made));
    }
    fs::remove_all(work);
    ctx.add_figure("figures", summary);
    ctx.set_summary_line("figures in " + ctx.dir());
  });
}

// exo-expert: records N closed-loop reflex episodes of one subject (an `expert.<run>` section) with
// its tuned gains at the policy rate into an HDF5 file in DESIGN.md's trajectory layout
// (episode_000, ...), exports episode 0 as an OpenSim .sto and re-publishes the gains as .par.
// Episode 0 starts from the gains' own initial offsets; episode k > 0 adds N(0, offset_std²) to
// each of the 7 offset coordinates, from a seed derived per episode.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/rng.h"
#include "gait/closed_loop.h"
#include "gait/measures.h"
#include "gait/walker.h"
#include "pipeline/progress.h"
#include "pipeline/stage.h"
#include "stages/gait_common.h"

namespace {

using namespace exo;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string find_output(const pipeline::StageSpec& s, const std::string& ext) {
  for (const std::string& o : s.outputs)
    if (ends_with(o, ext)) return o;
  return "";
}

std::string fmt(const char* f, double a, double b = 0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    std::string key;
    for (const std::string& c : ctx.spec().config)
      if (c.rfind("expert.", 0) == 0) key = c;
    if (key.empty())
      throw InputError(ctx.spec().name + ".config", "exo-expert needs one expert.<run> section");
    const Node& e = ctx.section(key);
    const Node& root = ctx.config().root;
    const std::string run = key.substr(7);
    const std::string subject = e.get_string("subject", run);
    const std::string init_name = stages::controller_initial_state(root);
    std::string gains_file;
    for (const std::string& in : ctx.spec().inputs)
      if (ends_with(in, ".par")) gains_file = ctx.input(in);
    if (gains_file.empty())
      throw InputError(ctx.spec().name + ".inputs", "exo-expert needs a gains .par input");

    const model::ModelSpec spec = stages::load_subject_model(root, ctx.config().base_dir, subject);
    const sim::Model model(spec, stages::load_sim_options(root));
    const control::ControllerSpec ctrl = gait::make_controller(model);
    const control::ReflexGains gains = stages::load_gains(ctrl.layout, gains_file);
    const model::InitialState& init =
        stages::find_init(spec, init_name, "controller.initial_state");

    const int episodes = static_cast<int>(e.get_int("episodes", 1));
    const double duration = e.get_double("duration", 20);
    const double rate = e.get_double("rate", 100);
    const double offset_std = e.get_double("offset_std", 0.0);
    const bool require_no_fall = e.get_bool("require_no_fall", true);
    const double steps_per_record = 1.0 / (rate * ctrl.control_step);
    const int record_every = static_cast<int>(std::lround(steps_per_record));
    if (record_every < 1 || std::abs(steps_per_record - record_every) > 1e-9)
      throw InputError(key + ".rate", "expected a divisor of the control rate " +
                                          fmt("%g Hz", 1 / ctrl.control_step) + ", got " +
                                          fmt("%g", rate));

    const std::string h5_name = find_output(ctx.spec(), ".h5"),
                      sto_name = find_output(ctx.spec(), ".sto"),
                      par_name = find_output(ctx.spec(), ".par");
    if (h5_name.empty())
      throw InputError(ctx.spec().name + ".outputs", "exo-expert writes one .h5 output");
    io::H5Writer w(ctx.output(h5_name));
    w.set_provenance(ctx.provenance());
    pipeline::Progress progress("exo-expert " + run, episodes, "episodes");
    int falls = 0;
    double speed_sum = 0;
    gait::Trajectory first;
    for (int k = 0; k < episodes; ++k) {
      ctx.throw_if_stopped();
      const std::uint64_t seed = gait::episode_seed(ctx.seed(), k);
      gait::RolloutOptions ro;
      ro.duration = duration;
      ro.record_every = record_every;
      ro.stop = [&] { return ctx.stop_requested(); };
      ro.extra_offsets = gait::episode_offsets(ctx.seed(), k, offset_std);
      const gait::RolloutResult r = gait::rollout(model, ctrl, gains, init, ro);
      ctx.throw_if_stopped();
      const bool fell = r.failed();
      falls += fell ? 1 : 0;
      if (fell && require_no_fall)
        throw std::runtime_error("episode " + std::to_string(k) + " " + sim::to_string(r.status) +
                                 " at t = " + fmt("%.3f s", r.end_time));
      char group[32];
      std::snprintf(group, sizeof group, "/episode_%03d", k);
      stages::write_episode(w, group, r.trajectory, seed, fell, r.end_time);
      w.set_attribute(group, "average_speed", r.average_speed());
      speed_sum += r.average_speed();
      if (k == 0) first = r.trajectory;
      progress.update(k + 1,
                      "speed " + fmt("%.3f m/s", r.average_speed()) + (fell ? ", fell" : ""));
    }
    w.set_attribute("/", "subject", subject);
    w.set_attribute("/", "episodes", static_cast<std::int64_t>(episodes));
    w.set_attribute("/", "rate", rate);
    w.set_attribute("/", "gains_file", gains_file);
    w.commit();
    if (!sto_name.empty())
      io::save_sto(ctx.output(sto_name), stages::make_sto(spec, first, run + "_episode_000"));
    if (!par_name.empty()) stages::save_gains(ctrl.layout, gains, ctx.output(par_name));
    progress.finish();
    ctx.add_figure("episodes", static_cast<double>(episodes));
    ctx.add_figure("falls", static_cast<double>(falls));
    ctx.add_figure("average_speed", speed_sum / episodes);
    ctx.set_summary_line(run + ": " + std::to_string(episodes) + " episodes of " +
                         fmt("%.1f s", duration) + ", " + std::to_string(falls) +
                         " falls, mean speed " + fmt("%.3f m/s", speed_sum / episodes));
  });
}

// Schema of the `sweep` section: the reward-weight search (exo-sweep; study/sweep.h) and how the runner launches
// it (`launcher`, read by exo-pipeline; pipeline/runner.h).
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule sweep_section() {
  Rule s = Rule::map("the reward-weight sweep (exo-sweep): train, validate and compare every point × training seed");
  s.add("enabled", Rule::boolean("false: the stage writes a disabled sweep.json at once (training.reward: sweep_best "
                                 "is then refused)"));
  s.add("grid", Rule::map_of("reward term (velocity, grf, limit, disc) → the weights to try; terms left out stay 0; "
                             "the all-zero point is left out (default: velocity [0, 10], grf [0, -3], limit "
                             "[0, -0.1], disc [0, 10])",
                             Rule::number_list("weights of the term", "1")));
  s.add("points", Rule::map_of("instead of grid: label → weights by term (velocity, grf, limit, disc; absent: 0)",
                               Rule::map_of("weight per reward term", Rule::number("weight of the term", "1"))));
  s.add("seeds", Rule::number_list("training seeds N per point (as training.seed: N, derived from the sweep stage's "
                                   "seed); integers >= 0", "1"));
  s.add("total_steps", Rule::integer("training steps per job (point × seed): the sweep's own budget", 1, 1e12));
  Rule v = Rule::map("the validation rollouts (seeds drawn from the sweep stage's seed: apart from the evaluate "
                     "stage's reported seeds)");
  v.add("episodes", Rule::integer("rollouts per condition", 1, 10000));
  v.add("duration", Rule::number("length of each rollout; 0: evaluation.duration", "s", 0, 3600));
  s.add("validation", v);
  s.add("alignment", Rule::one_of("the alignment whose mean dissimilarity selects (default time: Table 1's)",
                                  {"time", "gait_cycle", "dtw"}));
  s.add("threads", Rule::integer("trainer and environment threads per rank; 0: this machine's threads / its ranks "
                                 "(results do not depend on it)", 0, 1024));
  s.add("checkpoint_every", Rule::integer("iterations between a job's checkpoints; 0: training.checkpoint_every", 0,
                                          1e9));
  Rule l = Rule::map("how exo-pipeline launches the stage (results do not depend on it)");
  l.add("ranks", Rule::integer("MPI ranks; 1: no mpirun, one process runs every job", 1, 1e6));
  l.add("hostfile", Rule::input_file("an Open MPI hostfile (several machines; the run folder must be on a file system "
                                     "they share)"));
  l.add("mpirun", Rule::string("the launcher executable (default: mpirun on PATH)"));
  l.add("oversubscribe", Rule::boolean("allow more ranks than cores (default: true when no hostfile is given)"));
  s.add("launcher", l);
  return s;
}

}  // namespace exo::pipeline

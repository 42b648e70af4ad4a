// Schema of the `study` section (exo-pipeline run): many full runs of the stage graph in one profile.
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule study_section() {
  Rule r = Rule::map(
      "a study: many runs of the whole stage graph, each with some config values set (as --set key=value). Either "
      "a grid (every combination of its values is one variant, in <runs dir>/variants/<variant>/) or named "
      "configurations, each run for its own training seeds (in <runs dir>/seeds/<configuration>/seed-<N>/). The "
      "profile's reports folder gets the summary over runs (reports/<profile>/study.md, study.json)");
  r.add("grid", Rule::map_of("config keys (dotted paths such as training.reward) and the values each takes; the "
                             "first key varies slowest",
                             Rule::string_list("the values, as --set would write them")));
  Rule configuration = Rule::map("one configuration: the values it sets and the training seeds it is run for");
  configuration.add("set", Rule::map_of("config keys (dotted paths) → the value, as --set would write it",
                                        Rule::string("the value")));
  configuration.add("seeds", Rule::string_list("the values of the seed key, one run each"), true);
  r.add("configurations",
        Rule::map_of("name (letters, digits, '-', '_') → configuration, in report order; reports of each run in "
                     "reports/<profile>/seeds/<name>/seed-<N>/",
                     configuration));
  r.add("seed_key", Rule::string("the replicate key: results are mean ± SD over its values for each combination "
                                 "of the other keys (default training.seed)"));
  return r;
}

}  // namespace exo::pipeline

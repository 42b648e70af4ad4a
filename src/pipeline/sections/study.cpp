// Schema of the `study` section (exo-pipeline run): many full runs of the stage graph in one profile.
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule study_section() {
  Rule r = Rule::map(
      "a study: every combination of the grid's values is one variant, the whole stage graph run with those "
      "values set (as --set key=value) in <runs dir>/variants/<variant>/; the report stage's folder gets the "
      "summary over variants (reports/<profile>/study.md, study.json)");
  r.add("grid", Rule::map_of("config keys (dotted paths such as training.reward) and the values each takes; the "
                             "first key varies slowest",
                             Rule::string_list("the values, as --set would write them")));
  r.add("seed_key", Rule::string("the replicate key: results are mean ± SD over its values for each combination "
                                 "of the other keys (default training.seed)"));
  return r;
}

}  // namespace exo::pipeline

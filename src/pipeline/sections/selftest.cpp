// Schema of the `selftest` section, read only by tests/pipeline's exo-selftest stage executable (the runner's
// own end-to-end tests: hashing, early cut-off, interruption and failure handling).
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule selftest_section() {
  Rule stage = Rule::map("behaviour of one self-test stage");
  stage.add("value", Rule::string("text mixed into every output"));
  stage.add("constant", Rule::boolean("outputs ignore the inputs (to test early cut-off)"));
  stage.add("sleep_s", Rule::number("time spent before publishing, checking for a stop request", "s", 0, 3600));
  stage.add("fail", Rule::boolean("exit 1 without writing outputs"));
  stage.add("skip_output", Rule::string("a declared output the stage does not write (to test that check)"));
  return Rule::map_of("per self-test stage name", stage);
}

}  // namespace exo::pipeline

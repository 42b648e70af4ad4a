// Schema of the `report` section (exo-report).
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule report_section() {
  Rule r = Rule::map("the report: reports/<profile>/{index.html, report.md, report.h5, metrics.json}");
  r.add("title", Rule::string("the report's title"));
  return r;
}

}  // namespace exo::pipeline

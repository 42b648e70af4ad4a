// Schema of the `render` section (exo-render): Figure 1 and Figure 2.
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule render_section() {
  Rule r = Rule::map("the figures (OSMesa filmstrips, gnuplot plots)");
  r.add("skip_initial", Rule::number("seconds ignored at the start of every episode before strides are taken", "s",
                                     0, 3600));
  r.add("frames", Rule::integer("filmstrip frames per stride (Figure 1)", 1, 32));
  return r;
}

}  // namespace exo::pipeline

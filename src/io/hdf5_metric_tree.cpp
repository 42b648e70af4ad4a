// write_metric_tree (io/hdf5.h): a metrics tree written through H5Writer's public calls. Split from hdf5.cpp,
// which holds the writer and the reader themselves.
#include <cmath>
#include <cstdint>

#include "core/node.h"
#include "io/hdf5.h"

namespace exo::io {

void write_metric_tree(H5Writer& w, const std::string& group, const Node& n) {
  /* metric entries {mean, sd, n, units, rollouts: [...]} become a dataset with attributes */
  if (n.is_map() && n.find("rollouts") && n.find("mean")) {
    std::vector<double> v;
    for (const Node& x : n.at("rollouts").items()) v.push_back(x.is_number() ? x.as_double() : NAN);
    w.write_vector(group, v, n.get_string("units", ""));
    for (const char* k : {"mean", "sd"}) {
      const Node* x = n.find(k);
      w.set_attribute(group, k, x && x->is_number() ? x->as_double() : NAN);
    }
    w.set_attribute(group, "n", static_cast<std::int64_t>(n.get_double("n", 0)));
    return;
  }
  if (n.is_map()) {
    for (const auto& e : n.entries()) write_metric_tree(w, group + "/" + e.key, e.value);
  } else if (n.is_scalar()) {
    const std::string parent = group.substr(0, group.find_last_of('/'));
    const std::string name = group.substr(group.find_last_of('/') + 1);
    if (n.is_number()) {
      w.set_attribute(parent.empty() ? "/" : parent, name, n.as_double());
    } else {
      w.set_attribute(parent.empty() ? "/" : parent, name, n.text());
    }
  }
}

}  // namespace exo::io

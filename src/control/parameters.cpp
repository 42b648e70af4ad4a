#include "control/parameters.h"

#include <cmath>
#include <sstream>

namespace exo::control {

namespace {
std::string format_number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}
}  // namespace

std::optional<std::size_t> ParamLayout::find(std::string_view name) const {
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (params[i].name == name) return i;
  }
  return std::nullopt;
}

std::size_t ParamLayout::index(std::string_view name) const {
  auto i = find(name);
  EXO_DEMAND(i.has_value(), "unknown parameter " + std::string(name));
  return *i;
}

ReflexGains make_initial_gains(const ParamLayout& layout) {
  ReflexGains g;
  g.values.reserve(layout.size());
  for (const ParamSpec& p : layout.params) g.values.push_back(p.init_mean);
  return g;
}

ReflexGains make_gains(const ParamLayout& layout, std::span<const ParamValue> values,
                       std::string_view source) {
  ReflexGains g;
  g.values.assign(layout.size(), 0.0);
  std::vector<const ParamValue*> seen(layout.size(), nullptr);
  for (const ParamValue& v : values) {
    auto i = layout.find(v.name);
    if (!i) {
      throw InputError(v.mark, v.name,
                       "unknown parameter (expected one of the " + std::to_string(layout.size()) +
                           " ControllerGH2010v12 parameters, e.g. " + layout.params.front().name +
                           ")");
    }
    if (seen[*i] != nullptr) {
      throw InputError(v.mark, v.name,
                       "parameter given twice (first at " + seen[*i]->mark.str() + ")");
    }
    const ParamSpec& p = layout.params[*i];
    if (!std::isfinite(v.value) || v.value < p.lower || v.value > p.upper) {
      throw InputError(v.mark, v.name,
                       "expected a value in [" + format_number(p.lower) + ", " +
                           format_number(p.upper) + "], got " + format_number(v.value));
    }
    seen[*i] = &v;
    g.values[*i] = v.value;
  }
  std::string missing;
  std::size_t n_missing = 0;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    if (seen[i] == nullptr) {
      missing += (n_missing == 0 ? "" : ", ") + layout.params[i].name;
      ++n_missing;
    }
  }
  if (n_missing > 0) {
    throw InputError(source, "missing " + std::to_string(n_missing) + " of " +
                                 std::to_string(layout.size()) +
                                 " controller parameters: " + missing);
  }
  return g;
}

bool gains_within_bounds(const ParamLayout& layout, const ReflexGains& gains) {
  if (gains.values.size() != layout.size()) return false;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    double v = gains.values[i];
    if (!std::isfinite(v) || v < layout.params[i].lower || v > layout.params[i].upper) return false;
  }
  return true;
}

std::vector<ParamValue> named_values(const ParamLayout& layout, const ReflexGains& gains) {
  EXO_DEMAND(gains.values.size() == layout.size(), "gains do not match the parameter layout");
  std::vector<ParamValue> out;
  out.reserve(layout.size());
  for (std::size_t i = 0; i < layout.size(); ++i)
    out.push_back({layout.params[i].name, gains.values[i], {}});
  return out;
}

std::vector<CoordinateOffset> initial_state_offsets(const ParamLayout& layout,
                                                    const ReflexGains& gains) {
  EXO_DEMAND(gains.values.size() == layout.size(), "gains do not match the parameter layout");
  std::vector<CoordinateOffset> out;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    if (layout.params[i].role == ParamRole::kInitialOffset) {
      out.push_back({layout.params[i].coordinate, gains.values[i]});
    }
  }
  return out;
}

}  // namespace exo::control

// The controller's free parameters as one flat named vector with bounds, named as in SCONE's .par
// files ("S00011.vasti.KF", "stance_load_threshold", "knee_angle_r.offset"), and their mapping from
// named values.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace exo::control {

/// What a parameter acts on: a reflex coefficient or gait threshold, or an offset on the initial
/// state.
enum class ParamRole { kController, kInitialOffset };

/// One free parameter: SCONE name, CMA-ES initial mean and std (`~mean<min,max>` in the .scone),
/// and bounds.
struct ParamSpec {
  std::string name;  ///< SCONE parameter name, e.g. "S00011.vasti.KF".
  double init_mean;  ///< initial mean from the controller / scenario file.
  double init_std;   ///< initial std: given, or SCONE's auto_std_factor · |mean|
                     ///< (GH2010v12: 0.05) with floor 0.01.
  double lower;      ///< lower bound (inclusive).
  double upper;      ///< upper bound (inclusive).
  ParamRole role = ParamRole::kController;
  /// For kInitialOffset: the coordinate whose initial value the offset is added to [rad]
  /// ("hip_flexion_r").
  std::string coordinate;
};

/// A flat, ordered list of parameter declarations (the order of SCONE's .par files).
struct ParamLayout {
  std::vector<ParamSpec> params;  ///< in .par order.

  /// Number of parameters.
  std::size_t size() const { return params.size(); }
  /// Index of `name`, or nullopt.
  std::optional<std::size_t> find(std::string_view name) const;
  /// Index of `name`; a missing name is a bug (EXO_DEMAND).
  std::size_t index(std::string_view name) const;
};

/// Values for every parameter of a layout, in its order (the vector a tuner varies).
struct ReflexGains {
  std::vector<double> values;  ///< one per ParamLayout entry, same order.
};

/// A named value from some source (a .par line, a config key), with its place for error messages.
struct ParamValue {
  std::string name;    ///< SCONE parameter name.
  double value = 0.0;  ///< the value (a .par file's `best` column).
  SourceMark mark;     ///< where it came from (file:line:col), for errors.
};

/// The initial means of every parameter.
ReflexGains make_initial_gains(const ParamLayout& layout);

/// Gains from named values that must cover the layout exactly: an unknown or repeated name throws
/// InputError at its mark ("<file>:<line>: <name>: unknown parameter …"), a value outside the
/// bounds or not finite too, and a parameter without a value throws InputError naming `source` and
/// every missing name.
ReflexGains make_gains(const ParamLayout& layout, std::span<const ParamValue> values,
                       std::string_view source);

/// Whether every value is finite and inside its bounds (count matches the layout).
bool gains_within_bounds(const ParamLayout& layout, const ReflexGains& gains);

/// The gains as named values in layout order (for writing a .par; marks empty).
std::vector<ParamValue> named_values(const ParamLayout& layout, const ReflexGains& gains);

/// An offset on a coordinate's initial value (SCONE initial_state_offset, "<coordinate>.offset").
struct CoordinateOffset {
  std::string coordinate;  ///< SCONE coordinate name ("knee_angle_r").
  double offset = 0.0;     ///< [rad] added to the init-state file's value.
};

/// The kInitialOffset parameters of `gains`, in layout order.
std::vector<CoordinateOffset> initial_state_offsets(const ParamLayout& layout,
                                                    const ReflexGains& gains);

}  // namespace exo::control

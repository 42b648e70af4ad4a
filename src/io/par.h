// SCONE parameter files (.par): one parameter per line, "name best mean std", whitespace-separated
// (SCONE writes the name padded to 32 columns, then tab-separated numbers). Read and written
// exactly; no comments in the format (SCONE's reader has none), so provenance goes next to the
// file.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace exo::io {

/// One line of a .par file.
struct ParEntry {
  std::string name;   ///< SCONE parameter name ("S00011.vasti.KF").
  double best = 0.0;  ///< the best value found (the one a simulation uses).
  double mean = 0.0;  ///< the optimiser's mean at the end.
  double std = 0.0;   ///< the optimiser's standard deviation at the end (≥ 0).
  SourceMark mark;    ///< where it was read (file:line:col of the name); empty for
                      ///< entries made in code.
};

/// Parses .par text; `name` is used in error positions. Blank lines are skipped; every other line
/// must be a name and three finite numbers (std ≥ 0) and names must be unique, else InputError
/// "<name>:<line>:<col>: …".
std::vector<ParEntry> parse_par(std::string_view text, const std::string& name);

/// Reads and parses a .par file (InputError names the file on any problem).
std::vector<ParEntry> load_par_file(const std::string& path);

/// The .par text of `entries` in SCONE's layout; numbers in the shortest form that reads back to
/// the same double.
std::string format_par(std::span<const ParEntry> entries);

/// Writes `entries` to `path` atomically (io/atomic_file.h).
void save_par_file(const std::string& path, std::span<const ParEntry> entries);

}  // namespace exo::io

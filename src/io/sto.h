// OpenSim storage (.sto) tables: the plain-text time series that OpenSim and SCONE open (version=3
// header, tab-separated, one row per sample). Only src/io touches files; formatting and parsing are
// pure functions.
#pragma once

#include <string>
#include <vector>

namespace exo::io {

/// A table for an OpenSim .sto file: a time column plus named data columns, row-major.
struct StoTable {
  std::string name = "exorehab";  ///< first header line (OpenSim shows it as the table name).
  bool in_degrees = false;  ///< the `inDegrees` header flag (our trajectories are in radians).
  std::vector<std::string> columns;  ///< data column labels, without "time".
  std::vector<double> time;          ///< [s], one entry per row.
  std::vector<double> values;        ///< row-major, time.size() × columns.size().
};

/// The .sto text of `table`: header (name, version=3, OpenSimVersion, DataType=double, nRows,
/// nColumns including time, inDegrees, endheader), the tab-separated label row and the rows with 17
/// significant digits (a parse of the text gives back the exact doubles). EXO_DEMANDs a consistent
/// table.
std::string format_sto(const StoTable& table);

/// Parses .sto text (OpenSim versions 1 and 3 headers); `where` names the source in errors. Throws
/// exo::InputError ("<where>:<line>: expected N values, got M") on malformed text.
StoTable parse_sto(const std::string& text, const std::string& where);

/// Writes `table` to `path` atomically (temp file + rename, io/atomic_file.h). Throws InputError on
/// I/O failure.
void save_sto(const std::string& path, const StoTable& table);

/// Reads and parses the file at `path`. Throws InputError naming the file on failure.
StoTable load_sto(const std::string& path);

}  // namespace exo::io

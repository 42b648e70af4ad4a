// Training logs as CSV: a header once, one row per iteration, flushed after every row; a resumed run truncates
// rows written after the checkpoint it resumes from and appends, so the log continues without a gap or duplicate.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "core/table.h"

namespace exo::io {

/// An append-only CSV file with a fixed header.
class CsvLog {
 public:
  /// Starts a new log at `path` (replacing any old file) with the given column names.
  static CsvLog create(const std::string& path, const std::vector<std::string>& columns);
  /// Continues an existing log: checks that its header equals `columns`, keeps the first `keep_rows` data rows
  /// and drops later ones (written after the checkpoint). Throws InputError when the file is missing, its header
  /// differs, or it has fewer than keep_rows rows.
  static CsvLog resume(const std::string& path, const std::vector<std::string>& columns, long keep_rows);

  CsvLog(CsvLog&& other) noexcept;
  CsvLog& operator=(CsvLog&&) = delete;
  CsvLog(const CsvLog&) = delete;
  ~CsvLog();

  /// Appends one row (values in column order; NaN is written as "nan") and flushes it to the OS.
  void append(const std::vector<double>& values);
  long rows() const { return rows_; }

 private:
  CsvLog(std::string path, std::FILE* f, size_t columns, long rows);
  std::string path_;
  std::FILE* file_ = nullptr;
  size_t columns_ = 0;
  long rows_ = 0;
};

/// A parsed CSV log (for tests and plotting): header names and rows of numbers.
/// The table a CSV log holds (core/table.h).
using CsvTable = exo::Table;

/// Reads a CSV written by CsvLog; throws InputError naming the file and line on malformed content.
CsvTable read_csv_log(const std::string& path);

}  // namespace exo::io

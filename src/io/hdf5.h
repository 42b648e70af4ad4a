// The HDF5 store (C++ API). Files are written under a temporary name and published atomically; the root carries
// provenance attributes; datasets are chunked, gzip+shuffle, each with a `units` attribute (and `columns` for 2-D).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "io/provenance.h"

namespace exo::io {

/// A row-major 2-D array of doubles read back from a file.
struct Matrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<double> data;  ///< rows * cols values, row-major.
  double at(std::size_t r, std::size_t c) const { return data[r * cols + c]; }
};

/// Writes one HDF5 file atomically. Paths are absolute within the file ("/episode_000/q"); missing groups are
/// created. The constructor creates the temp file on disk (a folder that cannot take it fails before any work);
/// the file is built in memory and commit() writes it there in one piece (a full disk is a WriteError from
/// commit(), disk_full()). Nothing is visible at the final path until commit(); destroying an uncommitted writer
/// removes the temp file. Methods throw an error naming the file and object on failure.
class H5Writer {
 public:
  explicit H5Writer(const std::string& path);
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  /// Root attributes: stage, config_hash, input_hashes (JSON text), seed, git_revision, program_version,
  /// start_time, end_time (filled at commit if empty) and config_yaml (variable-length UTF-8 strings).
  void set_provenance(const Provenance& p);
  /// Creates a group (and its parents).
  void create_group(const std::string& group);
  /// A 2-D dataset of `rows` × `cols` row-major doubles with its units and (optional) column names.
  void write_matrix(const std::string& path, std::size_t rows, std::size_t cols, const double* data,
                    std::string_view units, const std::vector<std::string>& columns = {});
  /// A 1-D dataset.
  void write_vector(const std::string& path, const std::vector<double>& values, std::string_view units);
  /// A 1-D uint8 dataset holding raw bytes (for example a PNG figure), with a `mime_type` attribute.
  void write_bytes(const std::string& path, std::string_view bytes, std::string_view mime_type);
  /// Attributes on a group or dataset (created if it is a missing group).
  void set_attribute(const std::string& object, const std::string& name, std::string_view value);
  void set_attribute(const std::string& object, const std::string& name, double value);
  void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
  /// Writes the file's image into the temp file, fsyncs it and renames it into place.
  void commit();

  const std::string& path() const { return path_; }

  struct Impl;  ///< private implementation (HDF5 objects stay inside io/hdf5.cpp).

 private:
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

/// Writes a metrics tree (metrics.json's shape) under `group`: each metric entry {mean, sd, n, units, rollouts} as
/// a dataset of the rollout values with mean/sd/n attributes, maps as groups, other scalars as attributes.
void write_metric_tree(H5Writer& w, const std::string& group, const Node& tree);

/// Reads an HDF5 file written by H5Writer (or any file with the same layout).
class H5Reader {
 public:
  /// Opens read-only; throws InputError naming the file when it is missing or not HDF5.
  explicit H5Reader(const std::string& path);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  bool exists(const std::string& object) const;
  /// A 1-D or 2-D numeric dataset as doubles (1-D gives cols = 1).
  Matrix read_matrix(const std::string& path) const;
  std::string read_bytes(const std::string& path) const;
  /// String, float or integer attributes; throw InputError if missing or of another type.
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  double read_double_attribute(const std::string& object, const std::string& name) const;
  std::int64_t read_int_attribute(const std::string& object, const std::string& name) const;
  bool has_attribute(const std::string& object, const std::string& name) const;
  /// The names of a group's members (sorted).
  std::vector<std::string> list(const std::string& group) const;
  /// The `columns` attribute of a dataset (empty if none).
  std::vector<std::string> read_columns(const std::string& path) const;
  /// The file's path as opened.
  const std::string& path() const { return path_; }

  struct Impl;  ///< private implementation.

 private:
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exo::io

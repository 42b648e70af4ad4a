#include "core/trajectory.h"

#include <cmath>
#include <set>

#include "core/error.h"

namespace exo {

int Block::find_column(std::string_view name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

int Block::column(std::string_view block_name, std::string_view name) const {
  const int i = find_column(name);
  if (i >= 0) return i;
  std::string have;
  for (const auto& c : columns) have += (have.empty() ? "" : ", ") + c;
  throw InputError(block_name,
                   "expected a column \"" + std::string(name) + "\", got columns [" + have + "]");
}

Block make_block(std::string units, std::vector<std::string> columns, Eigen::Index samples) {
  Block b;
  b.units = std::move(units);
  b.values = RowMatrix::Zero(samples, static_cast<Eigen::Index>(columns.size()));
  b.columns = std::move(columns);
  return b;
}

const Block* Trajectory::find_extra(std::string_view name) const {
  for (const auto& [n, b] : extra)
    if (n == name) return &b;
  return nullptr;
}

namespace {

std::optional<std::string> check_block(const std::string& name, const Block& b,
                                       Eigen::Index samples) {
  if (b.empty()) return std::nullopt;
  if (b.values.rows() != samples)
    return name + ": expected " + std::to_string(samples) + " rows (one per time sample), got " +
           std::to_string(b.values.rows());
  if (static_cast<Eigen::Index>(b.columns.size()) != b.values.cols())
    return name + ": expected " + std::to_string(b.values.cols()) + " column names, got " +
           std::to_string(b.columns.size());
  return std::nullopt;
}

}  // namespace

std::optional<std::string> validate(const Trajectory& t) {
  for (Eigen::Index i = 0; i < t.time.size(); ++i) {
    if (!std::isfinite(t.time[i]))
      return "time: expected finite values, got " + std::to_string(t.time[i]);
    if (i > 0 && !(t.time[i] > t.time[i - 1]))
      return "time: expected strictly increasing values, got " + std::to_string(t.time[i]) +
             " after " + std::to_string(t.time[i - 1]) + " at row " + std::to_string(i);
  }
  for (const auto& [name, member] : kTrajectoryBlocks)
    if (auto e = check_block(name, t.*member, t.samples())) return e;
  std::set<std::string> seen;
  for (const auto& [name, b] : t.extra) {
    if (name.empty()) return std::string("extra: expected a block name, got an empty one");
    if (name == "time") return std::string("extra: \"time\" is not an extra block");
    for (const auto& [known, member] : kTrajectoryBlocks)
      if (name == known) return "extra: \"" + name + "\" is a named block of the trajectory";
    if (!seen.insert(name).second) return "extra: duplicated block \"" + name + "\"";
    if (auto e = check_block(name, b, t.samples())) return e;
  }
  if (!std::isfinite(t.duration) || t.duration < 0)
    return "duration: expected a finite value >= 0, got " + std::to_string(t.duration);
  return std::nullopt;
}

}  // namespace exo

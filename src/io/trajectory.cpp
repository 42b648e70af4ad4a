#include "io/trajectory.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"

namespace exo::io {

namespace {

std::string join(const std::string& parent, const std::string& name) {
  if (parent.empty() || parent == "/") return "/" + name;
  return (parent.back() == '/' ? parent : parent + "/") + name;
}

/* index of an "episode_NNN" name, or -1 */
int episode_index(const std::string& name) {
  const std::string prefix = "episode_";
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return -1;
  int v = 0;
  for (std::size_t i = prefix.size(); i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || v > 100000000) return -1;
    v = v * 10 + (name[i] - '0');
  }
  return v;
}

void write_block(H5Writer& w, const std::string& path, const Block& b) {
  w.write_matrix(path, static_cast<std::size_t>(b.values.rows()),
                 static_cast<std::size_t>(b.values.cols()), b.values.data(), b.units, b.columns);
}

Block read_block(const H5Reader& r, const std::string& file, const std::string& path,
                 Eigen::Index samples) {
  const Matrix m = r.read_matrix(path);
  if (static_cast<Eigen::Index>(m.rows) != samples)
    throw InputError(file, path + ": expected " + std::to_string(samples) +
                               " rows (one per time sample), got " + std::to_string(m.rows));
  Block b;
  b.units = r.has_attribute(path, "units") ? r.read_string_attribute(path, "units") : "";
  b.columns = r.read_columns(path);
  if (b.columns.empty() && m.cols == 1) b.columns = {path.substr(path.rfind('/') + 1)};
  if (b.columns.size() != m.cols)
    throw InputError(file, path + ": expected " + std::to_string(m.cols) +
                               " names in attribute columns, got " +
                               std::to_string(b.columns.size()));
  b.values = Eigen::Map<const RowMatrix>(m.data.data(), static_cast<Eigen::Index>(m.rows),
                                         static_cast<Eigen::Index>(m.cols));
  return b;
}

Trajectory read_episode(const H5Reader& r, const std::string& file, const std::string& g) {
  Trajectory t;
  const std::string time_path = g + "/time";
  if (!r.exists(time_path)) throw InputError(file, g + ": expected a dataset time, found none");
  const Matrix time = r.read_matrix(time_path);
  if (time.cols != 1)
    throw InputError(file, time_path + ": expected 1 column, got " + std::to_string(time.cols));
  t.time =
      Eigen::Map<const Eigen::VectorXd>(time.data.data(), static_cast<Eigen::Index>(time.rows));
  const std::vector<std::string> members = r.list(g);
  for (const auto& name : members) {
    if (name == "time") continue;
    const std::string p = g + "/" + name;
    Block* target = nullptr;
    for (const auto& [known, member] : kTrajectoryBlocks)
      if (name == known) target = &(t.*member);
    if (target) {
      *target = read_block(r, file, p, t.samples());
    } else if (r.has_attribute(p, "units")) {
      t.extra.emplace_back(name, read_block(r, file, p, t.samples()));
    }
  }
  t.seed = r.read_int_attribute(g, "seed");
  t.fell = r.read_int_attribute(g, "fell") != 0;
  t.duration = r.read_double_attribute(g, "duration");
  if (auto e = validate(t)) throw InputError(file, g + ": " + *e);
  return t;
}

}  // namespace

std::string episode_group_name(int i) {
  EXO_DEMAND(i >= 0, "episode index must be >= 0");
  char buf[32];
  std::snprintf(buf, sizeof buf, "episode_%03d", i);
  return buf;
}

void write_trajectory(H5Writer& w, const std::string& g, const Trajectory& t) {
  if (auto err = validate(t)) throw InputError(w.path(), g + ": " + *err);
  if (t.samples() == 0)
    throw InputError(w.path(), g + ": expected at least one time sample, got none");
  w.create_group(g);
  w.write_matrix(g + "/time", static_cast<std::size_t>(t.samples()), 1, t.time.data(), "s",
                 {"time"});
  for (const auto& [name, member] : kTrajectoryBlocks)
    if (!(t.*member).empty()) write_block(w, g + "/" + name, t.*member);
  for (const auto& [name, b] : t.extra)
    if (!b.empty()) write_block(w, g + "/" + name, b);
  w.set_attribute(g, "seed", t.seed);
  w.set_attribute(g, "fell", static_cast<std::int64_t>(t.fell ? 1 : 0));
  w.set_attribute(g, "duration", t.duration);
}

void write_trajectories(H5Writer& w, const std::vector<Trajectory>& episodes,
                        const std::string& parent) {
  if (!(parent.empty() || parent == "/")) w.create_group(parent);
  for (std::size_t e = 0; e < episodes.size(); ++e)
    write_trajectory(w, join(parent, episode_group_name(static_cast<int>(e))), episodes[e]);
}

std::vector<Trajectory> read_trajectories(const H5Reader& r, const std::string& file,
                                          const std::string& parent) {
  const std::string g = parent.empty() ? "/" : parent;
  std::vector<std::pair<int, std::string>> groups;
  for (const auto& name : r.list(g)) {
    const int i = episode_index(name);
    if (i >= 0) groups.emplace_back(i, name);
  }
  std::sort(groups.begin(), groups.end());
  std::vector<Trajectory> out;
  out.reserve(groups.size());
  for (const auto& [i, name] : groups) out.push_back(read_episode(r, file, join(g, name)));
  return out;
}

void save_trajectories(const std::string& path, const std::vector<Trajectory>& episodes,
                       const Provenance& provenance, const std::string& parent) {
  H5Writer w(path);
  w.set_provenance(provenance);
  write_trajectories(w, episodes, parent);
  w.commit();
}

std::vector<Trajectory> load_trajectories(const std::string& path, const std::string& parent) {
  const H5Reader r(path);
  return read_trajectories(r, path, parent);
}

}  // namespace exo::io

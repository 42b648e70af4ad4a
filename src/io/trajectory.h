// Trajectories in HDF5, in DESIGN.md's layout: one group per episode (`episode_000`, `episode_001`,
// …) under a parent group, holding 2-D datasets `time` [s] (one column "time"), `q`, `qdot`,
// `grf_r`, `grf_l`, `trunk_velocity`, `metabolic_power`, `excitation`, `activation`, `exo_torque`,
// `limit_torque` (and any extra blocks), each with a `units` attribute and a `columns` attribute;
// the episode group carries `seed` (int64), `fell` (int64 0/1) and `duration` (double, [s]). Empty
// blocks are not written and read back empty.
#pragma once

#include <string>
#include <vector>

#include "core/trajectory.h"
#include "io/hdf5.h"

namespace exo::io {

/// The episode group name for index `i` ("episode_000"; more digits past 999).
std::string episode_group_name(int i);

/// Writes one episode as the group `group` (its parents must exist) into an open writer. Throws
/// InputError naming the group when the episode fails exo::validate() or has no samples.
void write_trajectory(H5Writer& writer, const std::string& group, const Trajectory& episode);

/// Writes `episodes` as `<parent>/episode_000`, … into an open writer (parent "/" = the root; other
/// parents are created). Throws InputError naming the episode when one fails exo::validate() or has
/// no samples.
void write_trajectories(H5Writer& writer, const std::vector<Trajectory>& episodes,
                        const std::string& parent = "/");

/// Reads every `episode_NNN` group under `parent` in index order. Members with a `units` attribute
/// that are not named blocks become Trajectory::extra (sorted by name); other members are ignored.
/// A single-column dataset without a `columns` attribute gets its own name as the column name;
/// a missing `units` attribute reads as "". Other attributes of the episode group (for example
/// exo-sim's `status`) are not read. Throws InputError naming the file and dataset (`file` is the
/// name used in messages) for a missing `time`, row counts that disagree, a missing or wrong-length
/// `columns` attribute on a multi-column dataset, missing episode attributes, or an episode that
/// fails exo::validate().
std::vector<Trajectory> read_trajectories(const H5Reader& reader, const std::string& file,
                                          const std::string& parent = "/");

/// A whole file: provenance at the root, episodes under `parent`, published atomically.
void save_trajectories(const std::string& path, const std::vector<Trajectory>& episodes,
                       const Provenance& provenance, const std::string& parent = "/");

/// Opens `path` and reads the episodes under `parent` (read_trajectories).
std::vector<Trajectory> load_trajectories(const std::string& path, const std::string& parent = "/");

}  // namespace exo::io

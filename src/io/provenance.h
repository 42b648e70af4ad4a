// Provenance carried by every output file (DESIGN.md): config hash, input hashes, seed, git revision, program
// version, start/end time and the resolved config text.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/node.h"

namespace exo::io {

/// What produced an output file.
struct Provenance {
  std::string stage;                 ///< stage name ("train"), or the tool name for stand-alone tools.
  std::string config_hash;           ///< SHA-256 of the stage's resolved config (canonical JSON).
  std::vector<std::pair<std::string, std::string>> input_hashes;  ///< (path, SHA-256) of every input file.
  std::uint64_t seed = 0;            ///< the seed the stage derived for itself.
  std::string git_revision;          ///< `git rev-parse HEAD` of the source tree, "+dirty" if modified
                                     ///< (read when the stage runs, not when its binary was built).
  std::string executable_hash;       ///< SHA-256 of the running executable: the binary that wrote the
                                     ///< file (equals the runner's lock entry for the stage).
  std::string program_version;       ///< exorehab's version (CMake project version).
  std::string start_time;            ///< UTC, ISO 8601.
  std::string end_time;              ///< UTC, ISO 8601 (set when the file is published).
  std::string config_yaml;           ///< the resolved config (UTF-8 YAML).
};

/// The current UTC time as ISO 8601 ("2026-12-13T06:31:04Z").
std::string utc_now_iso8601();

/// The git revision of the tree at `source_dir` ("<sha>" or "<sha>+dirty"); "unknown" when git or the repository
/// is unavailable. Runs `git` (read-only).
std::string git_revision(const std::string& source_dir);

/// SHA-256 of the running executable (/proc/self/exe); "unknown" when it cannot be read.
std::string executable_hash();

/// exorehab's program version.
std::string program_version();

/// The provenance as a tree and as one line of JSON (summary.json).
Node provenance_node(const Provenance& p);
std::string provenance_json(const Provenance& p);

}  // namespace exo::io

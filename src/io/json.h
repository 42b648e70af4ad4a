// JSON files through one library (nlohmann/json): trees (core/node.h) to JSON text, and strict JSON text back to
// trees. Every JSON the project writes (summary.json, metrics.json, the lock file, figure and tool output,
// provenance attributes) goes through to_json; every JSON it reads (the lock, summary.json, metrics.json) through
// parse_json, never through the YAML reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/node.h"

namespace exo::io {

/// JSON text of a tree, map order kept. An unquoted scalar that is true/false is a boolean; one that is an integer
/// literal is that integer; any other finite number is written as the shortest text that reads back as the same
/// double; everything else (quoted scalars, .inf/.nan as written in YAML) is a string; null is null. `indent` < 0
/// gives one line without spaces; otherwise one item per line, indented by `indent` spaces per level.
std::string to_json(const Node& node, int indent = -1);

/// The deepest nesting parse_json accepts.
inline constexpr std::size_t kMaxJsonDepth = 512;

/// Parses strict JSON (RFC 8259: no comments, no trailing commas, no YAML) into a tree whose paths are dotted
/// ("a.b", "a.list[2]") and whose marks name `source`. Numbers keep the text they were written with. Throws
/// InputError naming source:line:col on a syntax error or invalid UTF-8, and the key on a duplicate key or a
/// nesting deeper than kMaxJsonDepth.
Node parse_json(std::string_view text, const std::string& source);

/// parse_json of a file read with read_file (regular files of at most `max_bytes`).
Node load_json_file(const std::string& path, std::uintmax_t max_bytes = std::uintmax_t{64} << 20);

}  // namespace exo::io

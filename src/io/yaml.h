// YAML files → exo::Node (format-free config trees with file:line:col marks) and back.
#pragma once

#include <string>

#include "core/node.h"

namespace exo::io {

/// Parses YAML text into a Node tree; `name` is used in marks and messages. Duplicate keys, anchors/aliases
/// and merge keys are rejected (a config must say each thing once). Throws InputError with file:line:col; a `name`
/// that starts with "--set " is a command-line value, whose marks name it without a line and column.
Node parse_yaml(const std::string& text, const std::string& name);

/// Reads and parses a YAML file; throws InputError naming the file when it is missing or malformed.
Node load_yaml_file(const std::string& path);

/// Emits a tree as block-style YAML (strings quoted where YAML would read them as something else).
std::string to_yaml(const Node& node);

}  // namespace exo::io

// The config schema: every key of pipeline.yaml with its type, range or allowed values, unit and one-line doc.
// Validation runs before anything else and reports `file:line:col: key: expected X, got Y`.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/node.h"

namespace exo::pipeline {

/// One key's rule. Leaves check a scalar (or a list of scalars); maps have fixed children; map_of has free keys.
struct Rule {
  enum class Type { kInt, kNumber, kBool, kString, kEnum, kInputFile, kNumberList, kStringList, kMap, kMapOf };
  Type type = Type::kMap;
  std::string doc;    ///< one line: what the key does.
  std::string unit;   ///< SI unit or "1" (dimensionless); empty for non-numeric keys.
  double min = -std::numeric_limits<double>::infinity();  ///< inclusive lower bound (numbers, ints).
  double max = std::numeric_limits<double>::infinity();   ///< inclusive upper bound.
  bool min_exclusive = false;                              ///< lower bound is exclusive (> min).
  std::vector<std::string> allowed;                        ///< kEnum: the allowed values.
  std::vector<std::pair<std::string, Rule>> children;      ///< kMap: the known keys, in documentation order.
  std::vector<std::string> required;                       ///< kMap: keys that must be present.
  std::shared_ptr<Rule> element;                           ///< kMapOf: the rule for every value.

  /* builders */
  static Rule integer(std::string doc, double min = -std::numeric_limits<double>::infinity(),
                      double max = std::numeric_limits<double>::infinity(), std::string unit = "1");
  static Rule number(std::string doc, std::string unit, double min = -std::numeric_limits<double>::infinity(),
                     double max = std::numeric_limits<double>::infinity(), bool min_exclusive = false);
  static Rule boolean(std::string doc);
  static Rule string(std::string doc);
  static Rule one_of(std::string doc, std::vector<std::string> allowed);
  /// A path to an existing file, relative to the config file's folder; its content is hashed into every stage
  /// that reads the key.
  static Rule input_file(std::string doc);
  static Rule number_list(std::string doc, std::string unit);
  static Rule string_list(std::string doc);
  static Rule map(std::string doc);
  static Rule map_of(std::string doc, Rule element);

  /// Adds a child key to a kMap rule (builder style); returns *this.
  Rule& add(const std::string& key, Rule child, bool is_required = false);
  /// The child rule of `key` (kMap) or the element (kMapOf), or nullptr.
  const Rule* child(const std::string& key) const;
  /// "an integer ≥ 1", "a number in (0, 1]", "one of rk3, euler"...
  std::string expectation() const;
};

/// Validates `node` against `rule`; throws InputError at the first problem with its mark and dotted key.
/// `base_dir` resolves kInputFile paths (which must exist).
void validate(const Node& node, const Rule& rule, const std::string& base_dir);

/// As validate(), but required keys may be missing (for profile overrides and --set).
void validate_partial(const Node& node, const Rule& rule, const std::string& base_dir);

/// Collects the values of every kInputFile key under `node` (paths as written).
void collect_input_files(const Node& node, const Rule& rule, std::vector<std::string>& out);
/// The same, as the nodes themselves (for messages at their line:col).
void collect_input_file_nodes(const Node& node, const Rule& rule, std::vector<const Node*>& out);

/// The schema of pipeline.yaml: seed, stages, profiles and every config section.
const Rule& pipeline_schema();

/// The rule of one config section or sub-path ("training", "subjects.patient"), or nullptr.
const Rule* find_rule(const std::string& dotted);

/// Documentation of every key (markdown table: key, type, unit, doc) for `exo-pipeline schema`.
std::string schema_markdown();

/* config sections, one builder per file under sections/ */
Rule model_section();
Rule controller_section();
Rule tuning_section();
Rule expert_section();
Rule subjects_section();
Rule selftest_section();
Rule training_section();
Rule evaluation_section();
Rule sweep_section();
Rule metrics_section();
Rule report_section();
Rule render_section();
Rule study_section();

}  // namespace exo::pipeline

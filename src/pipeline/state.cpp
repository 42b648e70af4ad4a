#include "pipeline/state.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "io/atomic_file.h"
#include "io/hash.h"
#include "io/json.h"
#include "io/yaml.h"
#include "pipeline/schema.h"

namespace exo::pipeline {

namespace fs = std::filesystem;

static void canonical_rec(const Node& n, std::string& out) {
  switch (n.kind()) {
    case Node::Kind::kNull: out += "null"; break;
    case Node::Kind::kScalar:
      if (!n.quoted() && n.is_bool()) {
        out += n.as_bool() ? "true" : "false";
      } else if (!n.quoted() && n.is_number() && std::isfinite(n.as_double())) {
        char buf[64];
        const auto r = std::to_chars(buf, buf + sizeof buf, n.as_double());
        out.append(buf, r.ptr);
      } else {
        out += json_quote(n.text());
      }
      break;
    case Node::Kind::kSequence:
      out += '[';
      for (std::size_t i = 0; i < n.items().size(); ++i) {
        if (i) out += ',';
        canonical_rec(n.items()[i], out);
      }
      out += ']';
      break;
    case Node::Kind::kMap:
      out += '{';
      for (std::size_t i = 0; i < n.entries().size(); ++i) {
        if (i) out += ',';
        out += json_quote(n.entries()[i].key) + ":";
        canonical_rec(n.entries()[i].value, out);
      }
      out += '}';
      break;
  }
}

std::string canonical_json(const Node& node) {
  std::string out;
  canonical_rec(node, out);
  return out;
}

/* leaves as "a.b.c" → canonical value; sequences are leaves */
static void flatten(const Node& n, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (n.is_map() && !n.entries().empty()) {
    for (const auto& e : n.entries()) flatten(e.value, join_path(prefix, e.key), out);
  } else {
    out[prefix] = canonical_json(n);
  }
}

std::string lock_path(const PipelineConfig& config) { return (fs::path(config.runs_dir) / "pipeline.lock").string(); }

static Node string_map(const std::map<std::string, std::string>& m) {
  Node n = Node::make_map({}, "");
  for (const auto& [k, v] : m) n.set(k, string_node(v));
  return n;
}

void save_lock(const std::string& path, const LockFile& lock) {
  Node doc = Node::make_map({}, "");
  doc.set("schema", integer_node(std::int64_t{1}));
  Node stages = Node::make_map({}, "");
  for (const auto& [name, st] : lock.stages) {
    Node e = Node::make_map({}, "");
    e.set("hash", string_node(st.hash));
    e.set("definition", string_node(st.definition));
    e.set("exe", string_node(st.exe_hash));
    e.set("config", string_map(st.config_values));
    e.set("inputs", string_map(st.input_hashes));
    e.set("outputs", string_map(st.output_hashes));
    if (!st.input_data.empty()) e.set("input_data", string_map(st.input_data));
    if (!st.restored.empty()) e.set("restored", string_node(st.restored));
    e.set("finished", string_node(st.finished));
    e.set("wall_s", number_node(st.wall_s));
    stages.set(name, e);
  }
  doc.set("stages", stages);
  io::make_dirs(fs::path(path).parent_path().string());
  io::write_file_atomic(path, io::to_json(doc, 2) + "\n");
}

LockFile load_lock(const std::string& path) {
  LockFile lock;
  if (!io::file_exists(path)) return lock;
  try {
    const Node doc = io::load_json_file(path);
    const Node* stages = doc.find("stages");
    if (stages == nullptr || !stages->is_map()) return lock;
    for (const auto& e : stages->entries()) {
      StageState st;
      const Node& n = e.value;
      st.hash = n.get_string("hash", "");
      st.definition = n.get_string("definition", "");
      st.exe_hash = n.get_string("exe", "");
      st.finished = n.get_string("finished", "");
      st.wall_s = n.get_double("wall_s", 0);
      const auto read_map = [&](const char* key, std::map<std::string, std::string>& m) {
        if (const Node* x = n.find(key); x && x->is_map()) {
          for (const auto& kv : x->entries()) m[kv.key] = kv.value.is_scalar() ? kv.value.text() : "";
        }
      };
      read_map("config", st.config_values);
      read_map("inputs", st.input_hashes);
      read_map("outputs", st.output_hashes);
      read_map("input_data", st.input_data);
      st.restored = n.get_string("restored", "");
      lock.stages[e.key] = std::move(st);
    }
  } catch (const InputError& e) {
    /* a lock that does not parse is said loudly, never silently read as "nothing has run" */
    throw InputError(path, std::string("the run folder's record of finished stages does not parse (") + e.what() +
                               "); delete it to rerun every stage");
  }
  return lock;
}

std::vector<std::string> stage_executables(const std::string& bin_dir) {
  const std::string list = (fs::path(bin_dir) / kStageListFile).string();
  if (!io::file_exists(list)) throw InputError(list, "not found: the build writes it beside exo-pipeline (is the project built?)");
  std::vector<std::string> names;
  std::istringstream in(io::read_file(list, 1 << 16));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) names.push_back(line);
  return names;
}

std::string stage_executable(const PipelineConfig& config, const StageSpec& stage, const std::string& bin_dir) {
  const SourceMark mark{config.file, stage.mark.line, stage.mark.col};
  const std::vector<std::string> known = stage_executables(bin_dir);
  if (std::find(known.begin(), known.end(), stage.cmd) == known.end()) {
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    throw InputError(mark, "stages." + stage.name + ".cmd",
                     "\"" + stage.cmd.substr(0, 60) + "\" is not a stage executable of this build (" + list + ")");
  }
  const std::string exe = (fs::path(bin_dir) / stage.cmd).string();
  if (!io::file_exists(exe)) {
    throw InputError(mark, "stages." + stage.name + ".cmd", "executable " + exe + " not found (is the project built?)");
  }
  return exe;
}

StageState compute_state(const PipelineConfig& config, const StageSpec& stage, const std::string& bin_dir) {
  StageState st;
  const Node sc = stage_config(config, stage);
  for (const auto& e : sc.entries()) flatten(e.value, e.key, st.config_values);
  std::string def = "cmd=" + stage.cmd + "\nseed=" + std::to_string(stage_seed(config, stage)) + "\ninputs=";
  for (const auto& in : stage.inputs) def += json_quote(in) + ",";
  def += "\noutputs=";
  for (const auto& out : stage.outputs) def += json_quote(out) + ",";
  def += "\nconfig=";
  for (const auto& c : stage.config) def += json_quote(c) + ",";
  st.definition = def;
  for (const InputRef& in : resolve_inputs(config, stage)) {
    st.input_hashes[in.written] = io::file_exists(in.path) ? io::sha256_file(in.path) : "";
  }
  const std::string exe = stage_executable(config, stage, bin_dir);
  st.exe_hash = io::sha256_file(exe);
  std::string all = def + "\nexe=" + st.exe_hash + "\nconfig_values=" + canonical_json(sc) + "\ninput_hashes=";
  for (const auto& [k, v] : st.input_hashes) all += k + ":" + v + ",";
  st.hash = io::sha256_hex(all);
  return st;
}

static std::string describe_changes(const char* what, const std::map<std::string, std::string>& before,
                                    const std::map<std::string, std::string>& now) {
  std::vector<std::string> changed;
  for (const auto& [k, v] : now) {
    auto it = before.find(k);
    if (it == before.end()) {
      changed.push_back(k + " added");
    } else if (it->second != v) {
      changed.push_back(k + " changed");
    }
  }
  for (const auto& [k, v] : before) {
    if (!now.count(k)) changed.push_back(k + " removed");
  }
  if (changed.empty()) return {};
  std::string s = std::string(what) + " " + changed[0];
  if (changed.size() > 1) s += " (+" + std::to_string(changed.size() - 1) + " more)";
  return s;
}

namespace {

/* why a stage's outputs are not the ones its record wrote ("output X missing", "... changed since it was written"),
   "" when every one is there as written */
std::string outputs_as_written(const PipelineConfig& config, const StageSpec& stage, const StageState& old) {
  for (const std::string& out : stage.outputs) {
    const std::string p = (fs::path(stage_dir(config, stage.name)) / out).string();
    if (!io::file_exists(p)) return "output " + out + " missing";
    const auto oh = old.output_hashes.find(out);
    if (oh == old.output_hashes.end() || oh->second != io::sha256_file(p))
      return "output " + out + " changed since it was written";
  }
  return "";
}

}  // namespace

Freshness check_stage(const PipelineConfig& config, const StageSpec& stage, const LockFile& lock,
                      const std::string& bin_dir, const std::set<std::string>& pending) {
  Freshness f;
  f.current = compute_state(config, stage, bin_dir);
  const std::vector<InputRef> inputs = resolve_inputs(config, stage);
  std::string waiting;
  for (const InputRef& in : inputs) {
    if (!in.producer.empty() && pending.count(in.producer) && waiting.empty()) waiting = in.producer;
  }
  const auto it = lock.stages.find(stage.name);
  if (it == lock.stages.end()) {
    f.reason = "never run";
    return f;
  }
  const StageState& old = it->second;
  if (old.hash == f.current.hash) {
    if (std::string why = outputs_as_written(config, stage, old); !why.empty()) {
      f.reason = std::move(why);
      return f;
    }
    if (!waiting.empty()) {
      f.reason = "after " + waiting + " reruns";
      return f;
    }
    f.up_to_date = true;
    f.reason = "up to date";
    return f;
  }
  if (old.definition != f.current.definition) {
    f.reason = "stage definition changed";
  } else if (auto c = describe_changes("config", old.config_values, f.current.config_values); !c.empty()) {
    f.reason = c;
  } else if (old.exe_hash != f.current.exe_hash) {
    f.reason = "executable " + stage.cmd + " changed";
    f.only_executable = waiting.empty() && old.input_hashes == f.current.input_hashes &&
                        outputs_as_written(config, stage, old).empty();
  } else {
    for (const InputRef& in : inputs) {
      const auto oh = old.input_hashes.find(in.written);
      const std::string& now = f.current.input_hashes[in.written];
      if (now.empty()) {
        f.reason = !in.producer.empty() && pending.count(in.producer) ? "waits on " + in.producer
                                                                        : "input " + in.written + " missing";
        break;
      }
      if (oh == old.input_hashes.end() || oh->second != now) {
        const std::string shown = fs::path(in.path).lexically_relative(config.base_dir).string();
        f.reason = "input " + shown + " changed";
        break;
      }
    }
    if (f.reason.empty()) f.reason = "state changed";
  }
  return f;
}

}  // namespace exo::pipeline

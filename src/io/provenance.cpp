#include "io/provenance.h"

#include <cstdio>
#include <ctime>

#include "core/node.h"
#include "io/hash.h"
#include "io/json.h"

#ifndef EXO_VERSION
#define EXO_VERSION "unknown"
#endif

namespace exo::io {

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

static std::string run_capture(const std::string& cmd) {
  std::string out;
  FILE* f = ::popen(cmd.c_str(), "r");
  if (f == nullptr) return out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f) != nullptr) out += buf;
  if (::pclose(f) != 0) return {};
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

static std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string git_revision(const std::string& source_dir) {
  const std::string dir = shell_quote(source_dir);
  const std::string rev = run_capture("git -C " + dir + " rev-parse HEAD 2>/dev/null");
  if (rev.empty()) return "unknown";
  const std::string dirty =
      run_capture("git -C " + dir + " status --porcelain --untracked-files=no 2>/dev/null | head -c 1");
  return dirty.empty() ? rev : rev + "+dirty";
}

std::string program_version() { return EXO_VERSION; }

std::string executable_hash() {
  try {
    return sha256_file("/proc/self/exe");
  } catch (const std::exception&) {
    return "unknown";
  }
}

Node provenance_node(const Provenance& p) {
  Node n = Node::make_map({}, "");
  n.set("stage", string_node(p.stage));
  n.set("config_hash", string_node(p.config_hash));
  Node inputs = Node::make_map({}, "");
  for (const auto& [path, hash] : p.input_hashes) inputs.set(path, string_node(hash));
  n.set("input_hashes", inputs);
  n.set("seed", integer_node(p.seed));
  n.set("git_revision", string_node(p.git_revision));
  n.set("executable_hash", string_node(p.executable_hash));
  n.set("program_version", string_node(p.program_version));
  n.set("start_time", string_node(p.start_time));
  n.set("end_time", string_node(p.end_time));
  return n;
}

std::string provenance_json(const Provenance& p) { return to_json(provenance_node(p)); }

}  // namespace exo::io

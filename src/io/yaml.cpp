#include "io/yaml.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "io/atomic_file.h"

namespace exo::io {

static SourceMark mark_of(const YAML::Mark& m, const std::string& name) {
  /* yaml-cpp marks are 0-based; ours are 1-based */
  return SourceMark{name, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0};
}

static Node convert(const YAML::Node& y, const std::string& name, const std::string& path, int depth) {
  const SourceMark mark = mark_of(y.Mark(), name);
  if (depth > 64) throw InputError(mark, path, "nesting deeper than 64 levels");
  switch (y.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      return Node::make_null(mark, path);
    case YAML::NodeType::Scalar: {
      /* yaml-cpp tags plain scalars "?" and quoted ones "!" */
      const bool quoted = y.Tag() == "!";
      if (!quoted && (y.Scalar() == "~" || y.Scalar() == "null" || y.Scalar() == "Null" || y.Scalar() == "NULL")) {
        return Node::make_null(mark, path);
      }
      return Node::make_scalar(y.Scalar(), quoted, mark, path);
    }
    case YAML::NodeType::Sequence: {
      Node n = Node::make_sequence(mark, path);
      for (std::size_t i = 0; i < y.size(); ++i) {
        n.push_back(convert(y[i], name, path + "[" + std::to_string(i) + "]", depth + 1));
      }
      return n;
    }
    case YAML::NodeType::Map: {
      Node n = Node::make_map(mark, path);
      for (auto it = y.begin(); it != y.end(); ++it) {
        const SourceMark key_mark = mark_of(it->first.Mark(), name);
        if (!it->first.IsScalar()) throw InputError(key_mark, path, "map keys must be plain strings");
        const std::string key = it->first.Scalar();
        const std::string child_path = join_path(path, key);
        if (key == "<<") throw InputError(key_mark, child_path, "YAML merge keys are not supported");
        if (n.find(key) != nullptr) throw InputError(key_mark, child_path, "duplicate key");
        n.set(key, convert(it->second, name, child_path, depth + 1), key_mark);
      }
      return n;
    }
  }
  return Node::make_null(mark, path);
}

namespace {

/* The anchor check at the parser's event level: yaml-cpp's event parser does not expand aliases, so a billion-laughs
   file is refused before any tree is built, and a '&' or '*' inside a quoted string (a title, a JSON lock file) is
   never mistaken for one. */
class NoAnchors final : public YAML::EventHandler {
 public:
  explicit NoAnchors(const std::string& name) : name_(name) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { check(m, a); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { fail(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a, const std::string&) override { check(m, a); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    check(m, a);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    check(m, a);
  }
  void OnMapEnd() override {}

 private:
  void check(const YAML::Mark& m, YAML::anchor_t a) const {
    if (a != YAML::NullAnchor) fail(m);
  }
  [[noreturn]] void fail(const YAML::Mark& m) const {
    throw InputError(mark_of(m, name_), "", "YAML anchors and aliases are not supported");
  }
  const std::string& name_;
};

}  // namespace

Node parse_yaml(const std::string& text, const std::string& name) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    NoAnchors handler(name);
    while (parser.HandleNextDocument(handler)) {
    }
  } catch (const YAML::Exception& e) {
    throw InputError(mark_of(e.mark, name), "", "malformed YAML: " + e.msg);
  }
  try {
    std::vector<YAML::Node> docs = YAML::LoadAll(text);
    if (docs.size() > 1) throw InputError(SourceMark{name, 1, 1}, "", "expected one YAML document, got several");
    if (docs.empty()) return Node::make_null(SourceMark{name, 1, 1}, "");
    return convert(docs.front(), name, "", 0);
  } catch (const YAML::Exception& e) {
    throw InputError(mark_of(e.mark, name), "", "malformed YAML: " + e.msg);
  }
}

/* config and data text files are small: 16 MiB is far past any of them */
Node load_yaml_file(const std::string& path) { return parse_yaml(read_file(path, std::uintmax_t{16} << 20), path); }

static bool needs_quotes(const Node& n) {
  const std::string& t = n.text();
  if (n.quoted()) return true;
  if (t.empty()) return true;
  if (t.find_first_of(":#{}[],&*!|>'\"%@`\n") != std::string::npos) return true;
  if (t.front() == ' ' || t.back() == ' ' || (t.front() == '-' && !n.is_number())) return true;
  return false;
}

static void emit(const Node& n, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (n.is_map()) {
    if (n.entries().empty()) {
      out += " {}\n";
      return;
    }
    out += '\n';
    for (const auto& e : n.entries()) {
      out += pad + e.key + ":";
      if (e.value.is_scalar() || e.value.is_null()) {
        out += ' ';
        emit(e.value, indent + 2, out);
      } else {
        emit(e.value, indent + 2, out);
      }
    }
  } else if (n.is_sequence()) {
    if (n.items().empty()) {
      out += " []\n";
      return;
    }
    out += '\n';
    for (const Node& item : n.items()) {
      out += pad + "-";
      if (item.is_scalar() || item.is_null()) {
        out += ' ';
        emit(item, indent + 2, out);
      } else {
        emit(item, indent + 2, out);
      }
    }
  } else if (n.is_null()) {
    out += "null\n";
  } else {
    out += (needs_quotes(n) ? json_quote(n.text()) : n.text()) + "\n";
  }
}

std::string to_yaml(const Node& node) {
  std::string out;
  emit(node, 0, out);
  if (!out.empty() && out.front() == '\n') out.erase(0, 1);
  return out;
}

}  // namespace exo::io

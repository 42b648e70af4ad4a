#include "io/yaml.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "io/atomic_file.h"
#include "io/encoding.h"

namespace exo::io {

/* the deepest nesting a config or data file may have (no file of the project comes near it) */
constexpr int kMaxYamlDepth = 64;

static SourceMark mark_of(const YAML::Mark& m, const std::string& name) {
  /* a command-line value ("--set key=value") is one line: the override itself says where, a "1:1" would not */
  if (name.rfind("--set ", 0) == 0) return SourceMark{name, 0, 0};
  /* yaml-cpp marks are 0-based; ours are 1-based */
  return SourceMark{name, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0};
}

static Node convert(const YAML::Node& y, const std::string& name, const std::string& path, int depth) {
  const SourceMark mark = mark_of(y.Mark(), name);
  if (depth > kMaxYamlDepth)
    throw InputError(mark, path, "nesting deeper than " + std::to_string(kMaxYamlDepth) + " levels");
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
      /* the duplicate-key check against a sorted index: O(log n) per key, where Node::find is a linear scan (a
         map of n keys was O(n²)) */
      std::set<std::string> seen;
      for (auto it = y.begin(); it != y.end(); ++it) {
        const SourceMark key_mark = mark_of(it->first.Mark(), name);
        if (!it->first.IsScalar()) throw InputError(key_mark, path, "map keys must be plain strings");
        const std::string key = it->first.Scalar();
        const std::string child_path = join_path(path, key);
        if (key == "<<") throw InputError(key_mark, child_path, "YAML merge keys are not supported");
        if (!seen.insert(key).second) throw InputError(key_mark, child_path, "duplicate key");
        n.append(key, convert(it->second, name, child_path, depth + 1), key_mark);
      }
      return n;
    }
  }
  return Node::make_null(mark, path);
}

namespace {

/* The anchor and tag checks at the parser's event level: yaml-cpp's event parser does not expand aliases, so a
   billion-laughs file is refused before any tree is built, and a '&' or '*' inside a quoted string (a title, a JSON
   lock file) is never mistaken for one. A tag (!!str, !foo, a bare !) would be dropped by the tree: refused too.
   yaml-cpp reports an untagged node as "?" (plain) or "!" (quoted), the same "!" as a bare tag, so a node also
   counts as tagged when its text starts with '!' (an event's mark is where the node's properties begin). */
class NoAnchorsOrTags final : public YAML::EventHandler {
 public:
  NoAnchorsOrTags(const std::string& text, const std::string& name) : text_(text), name_(name) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { check(m, a, "?"); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { fail_anchor(m); }
  void OnScalar(const YAML::Mark& m, const std::string& tag, YAML::anchor_t a, const std::string&) override {
    check(m, a, tag);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string& tag, YAML::anchor_t a,
                       YAML::EmitterStyle::value) override {
    check(m, a, tag);
    enter(m);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& m, const std::string& tag, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    check(m, a, tag);
    enter(m);
  }
  void OnMapEnd() override { --depth_; }

 private:
  void check(const YAML::Mark& m, YAML::anchor_t a, const std::string& tag) const {
    if (a != YAML::NullAnchor) fail_anchor(m);
    const bool starts_with_bang = m.pos >= 0 && static_cast<std::size_t>(m.pos) < text_.size() && text_[m.pos] == '!';
    if ((tag != "?" && tag != "!") || starts_with_bang) {
      throw InputError(mark_of(m, name_), "", "YAML tags (" + quote_token(tag) +
                                                  ") are not supported: write the value plainly or quote it");
    }
  }
  /* the tree's own limit (convert), checked here first: yaml-cpp's parser gives up on deep nesting with "bad file" */
  void enter(const YAML::Mark& m) {
    if (++depth_ > kMaxYamlDepth)
      throw InputError(mark_of(m, name_), "", "nesting deeper than " + std::to_string(kMaxYamlDepth) + " levels");
  }
  [[noreturn]] void fail_anchor(const YAML::Mark& m) const {
    throw InputError(mark_of(m, name_), "", "YAML anchors and aliases are not supported");
  }
  const std::string& text_;
  const std::string& name_;
  int depth_ = 0;
};

/* yaml-cpp's message without the text it quotes ("unknown escape character: <the byte>"): the file's content is
   never printed, the mark says where */
std::string yaml_message(const std::string& msg) {
  std::string m = msg.substr(0, msg.find(": "));
  for (char& c : m)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return m.empty() ? "not YAML" : m;
}

/* the first byte that is not UTF-8, as a position: line and column (in bytes) */
void require_utf8(const std::string& text, const std::string& name) {
  const std::size_t bad = first_invalid_utf8(text);
  if (bad == std::string::npos) return;
  char byte[8];
  std::snprintf(byte, sizeof byte, "0x%02x", static_cast<unsigned char>(text[bad]));
  throw InputError(mark_at_offset(text, bad, name), "",
                   std::string("not valid UTF-8 (byte ") + byte + "): config text must be UTF-8");
}

}  // namespace

Node parse_yaml(const std::string& text, const std::string& name) {
  require_utf8(text, name);
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    NoAnchorsOrTags handler(text, name);
    while (parser.HandleNextDocument(handler)) {
    }
  } catch (const YAML::Exception& e) {
    throw InputError(mark_of(e.mark, name), "", "malformed YAML: " + yaml_message(e.msg));
  }
  try {
    std::vector<YAML::Node> docs = YAML::LoadAll(text);
    if (docs.size() > 1) throw InputError(SourceMark{name, 1, 1}, "", "expected one YAML document, got several");
    if (docs.empty()) return Node::make_null(SourceMark{name, 1, 1}, "");
    return convert(docs.front(), name, "", 0);
  } catch (const YAML::Exception& e) {
    throw InputError(mark_of(e.mark, name), "", "malformed YAML: " + yaml_message(e.msg));
  }
}

/* config and data text files are small: 16 MiB is far past any of them */
Node load_yaml_file(const std::string& path) {
  return parse_yaml(read_text_file(path, kMaxYamlBytes, "a YAML file"), path);
}

/* through yaml-cpp's emitter, which quotes keys and values wherever YAML would read them otherwise (": ", " #", a
   leading '-' or '&', ...); quoted strings stay quoted so that "12" does not come back as a number */
static void emit(const Node& n, YAML::Emitter& out) {
  switch (n.kind()) {
    case Node::Kind::kNull: out << YAML::Null; break;
    case Node::Kind::kScalar:
      if (n.quoted()) out << YAML::DoubleQuoted;
      out << n.text();
      break;
    case Node::Kind::kSequence:
      if (n.items().empty()) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const Node& item : n.items()) emit(item, out);
      out << YAML::EndSeq;
      break;
    case Node::Kind::kMap:
      if (n.entries().empty()) out << YAML::Flow;
      out << YAML::BeginMap;
      for (const Node::Entry& e : n.entries()) {
        out << YAML::Key << e.key << YAML::Value;
        emit(e.value, out);
      }
      out << YAML::EndMap;
      break;
  }
}

std::string to_yaml(const Node& node) {
  YAML::Emitter out;
  emit(node, out);
  EXO_DEMAND(out.good(), "YAML emitter: " + out.GetLastError());
  std::string text = out.c_str();
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

}  // namespace exo::io

#include "io/yaml.h"

#include "io/json.h"

#include <gtest/gtest.h>

namespace exo::io {
namespace {

TEST(Yaml, MarksAndPaths) {
  const Node n = parse_yaml("training:\n  lr: 3e-4\n  steps: \"12\"\nlist: [1, 2]\n", "p.yaml");
  const Node* lr = n.find_path("training.lr");
  ASSERT_NE(lr, nullptr);
  EXPECT_EQ(lr->mark().line, 2);
  EXPECT_EQ(lr->mark().col, 7);
  EXPECT_EQ(lr->path(), "training.lr");
  EXPECT_DOUBLE_EQ(lr->as_double(), 3e-4);
  EXPECT_TRUE(n.find_path("training.steps")->quoted());
  EXPECT_EQ(n.at("list").items()[1].path(), "list[1]");
  EXPECT_EQ(n.at("list").as_double_vector(), (std::vector<double>{1, 2}));
}

TEST(Yaml, RejectsDuplicatesAnchorsAndMalformed) {
  EXPECT_THROW(parse_yaml("a: 1\na: 2\n", "d.yaml"), InputError);
  EXPECT_THROW(parse_yaml("a: &x 1\nb: *x\n", "d.yaml"), InputError);
  EXPECT_THROW(parse_yaml("a: [1, 2\n", "d.yaml"), InputError);
  EXPECT_THROW(parse_yaml("a: 1\n---\nb: 2\n", "d.yaml"), InputError);
  try {
    parse_yaml("x: 1\ny:\n  z: 1\n  z: 2\n", "dup.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "dup.yaml:4:3: y.z: duplicate key");
  }
  /* '&' and '*' inside strings and comments are fine */
  EXPECT_NO_THROW(parse_yaml("a: \"x & *y\"  # & * here\nb: 2*3\n", "ok.yaml"));
}

TEST(Yaml, NullAndEmpty) {
  const Node n = parse_yaml("a: ~\nb:\n", "n.yaml");
  EXPECT_TRUE(n.at("a").is_null());
  EXPECT_TRUE(n.at("b").is_null());
  EXPECT_TRUE(parse_yaml("", "e.yaml").is_null());
}

TEST(Yaml, RoundTripThroughEmitter) {
  const std::string text =
      "seed: 1\nname: \"a: b\"\nnested:\n  list:\n    - 1\n    - x\n  map:\n    k: -2.5e-3\n  empty: {}\n";
  const Node a = parse_yaml(text, "a.yaml");
  const Node b = parse_yaml(to_yaml(a), "b.yaml");
  EXPECT_EQ(to_json(a), to_json(b));  // io/json.h
}

TEST(Yaml, MissingFileNamesIt) {
  try {
    load_yaml_file("/nonexistent/x.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace exo::io

namespace exo::io {
namespace {

/* Anchors are refused at the parser's event level: the tricks that got past the old line-by-line scan (an
   apostrophe flipping it into "quoted" mode, an anchor right after '{', an escaped quote) are refused before any
   alias is expanded, and quoted text with " *x" or " &x" (a report title, the same title in the JSON lock file)
   is text. */
TEST(Yaml, AnchorsAreRefusedAtTheEventLevel) {
  std::string laughs = "q0: [it's, &q0 [x,x,x,x,x,x,x,x,x,x]]\n";
  for (int k = 1; k <= 6; ++k) {
    laughs += "q" + std::to_string(k) + ": &q" + std::to_string(k) + " [";
    for (int j = 0; j < 10; ++j) laughs += std::string(j ? "," : "") + "*q" + std::to_string(k - 1);
    laughs += "]\n";
  }
  for (const std::string& text : {laughs, std::string("{&z0 k: v}\n"), std::string("[\"a\\\"\", &e0 x, *e0]\n"),
                                   std::string("a: &x 1\nb: *x\n")}) {
    try {
      (void)parse_yaml(text, "t.yaml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("anchors and aliases are not supported"), std::string::npos) << e.what();
    }
  }
  const Node title = parse_yaml("report: {title: \"Gait rehab *with* an exoskeleton & more\"}\n", "t.yaml");
  EXPECT_EQ(title.find_path("report.title")->as_string(), "Gait rehab *with* an exoskeleton & more");
  const Node json = parse_yaml("{\"config\": {\"report.title\": \"\\\"a *x b &y\\\"\"}}\n", "lock.json");
  EXPECT_EQ(json.find_path("config")->entries().front().value.as_string(), "\"a *x b &y\"");
}

}  // namespace
}  // namespace exo::io

namespace exo::io {
namespace {

std::string error_of(const std::string& text) {
  try {
    (void)parse_yaml(text, "t.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

/* Tags were dropped by the tree (`!!str 12` read as the number 12, `!foo x` as x): refused with line:col at the
   parser's event level, like anchors; a '!' inside a value or a quoted string stays text. */
TEST(Yaml, TagsAreRefusedWithTheirPosition) {
  EXPECT_EQ(error_of("a: 1\nb: !!str 12\n").rfind("t.yaml:2:4: ", 0), 0u) << error_of("a: 1\nb: !!str 12\n");
  EXPECT_NE(error_of("b: !!str 12\n").find("YAML tags"), std::string::npos);
  EXPECT_EQ(error_of("x:\n  y: !foo bar\n").rfind("t.yaml:2:6: ", 0), 0u) << error_of("x:\n  y: !foo bar\n");
  EXPECT_EQ(error_of("l: [1, ! 2]\n").rfind("t.yaml:1:8: ", 0), 0u) << error_of("l: [1, ! 2]\n");
  EXPECT_NE(error_of("m: !!map {a: 1}\n").find("YAML tags"), std::string::npos);
  EXPECT_NE(error_of("s: !!seq [1]\n").find("YAML tags"), std::string::npos);
  EXPECT_NE(error_of("!!map\na: 1\n").find("YAML tags"), std::string::npos);
  EXPECT_NE(error_of("? !k a\n: 1\n").find("YAML tags"), std::string::npos);
  const Node ok = parse_yaml("a: \"!!str\"\nb: x!y\nc: '!foo'\n", "t.yaml");
  EXPECT_EQ(ok.at("a").as_string(), "!!str");
  EXPECT_EQ(ok.at("b").as_string(), "x!y");
  EXPECT_EQ(ok.at("c").as_string(), "!foo");
}

/* Bytes that are not UTF-8 reached the HTML report from a config string: refused at load, naming the line and the
   column of the first bad byte. */
TEST(Yaml, NonUtf8IsRefusedWithItsPosition) {
  EXPECT_EQ(error_of("a: 1\nreport: {title: \"ok \xff\"}\n").rfind("t.yaml:2:21: ", 0), 0u)
      << error_of("a: 1\nreport: {title: \"ok \xff\"}\n");
  EXPECT_NE(error_of("t: \xc0\xaf\n").find("not valid UTF-8 (byte 0xc0)"), std::string::npos);  // overlong '/'
  EXPECT_NE(error_of("t: \xed\xa0\x80\n").find("UTF-8"), std::string::npos);                    // a surrogate
  EXPECT_NE(error_of("t: \xf4\x90\x80\x80\n").find("UTF-8"), std::string::npos);                // > U+10FFFF
  EXPECT_NE(error_of("t: \xe2\x82\n").find("UTF-8"), std::string::npos);                        // truncated
  EXPECT_NE(error_of("\x80: 1\n").find("t.yaml:1:1: "), std::string::npos);                     // lone continuation
  const Node ok = parse_yaml("t: \"Gangrehabilitation \xc3\xa4 \xe2\x86\x92 \xf0\x9f\xa6\xb5\"\n", "t.yaml");
  EXPECT_EQ(ok.at("t").as_string(), "Gangrehabilitation \xc3\xa4 \xe2\x86\x92 \xf0\x9f\xa6\xb5");
}

/* Two trees are the same: kinds, key order, texts and whether scalars were quoted. */
void expect_same_tree(const Node& a, const Node& b) {
  ASSERT_EQ(a.kind(), b.kind()) << a.path();
  EXPECT_EQ(a.text(), b.text()) << a.path();
  EXPECT_EQ(a.quoted(), b.quoted()) << a.path() << " " << a.text();
  ASSERT_EQ(a.entries().size(), b.entries().size()) << a.path();
  for (std::size_t i = 0; i < a.entries().size(); ++i) {
    EXPECT_EQ(a.entries()[i].key, b.entries()[i].key);
    expect_same_tree(a.entries()[i].value, b.entries()[i].value);
  }
  ASSERT_EQ(a.items().size(), b.items().size()) << a.path();
  for (std::size_t i = 0; i < a.items().size(); ++i) expect_same_tree(a.items()[i], b.items()[i]);
}

/* `exo-pipeline config` printed keys with ": ", "#" or a leading "-" unquoted, so its output did not parse back:
   to_yaml goes through yaml-cpp's emitter and round-trips to the same tree. */
TEST(Yaml, EmittedYamlRoundTripsNastyKeysAndValues) {
  const std::string text =
      "\"a: b\": 1\n"
      "\"x #y\": \"v #w\"\n"
      "\"-lead\": \"-v\"\n"
      "\"- item\": \"? q\"\n"
      "\"[k]\": \"{v}\"\n"
      "\"\": \"\"\n"
      "\"12\": \"12\"\n"
      "\"true\": \"null\"\n"
      "\" pad \": \" pad \"\n"
      "\"&x *y !z %w @v `u\": \"|>\"\n"
      "\"multi\\nline\": \"tab\\there \\\"q\\\" 'a' \\\\ \\u00e4\"\n"
      "plain: [1, -2.5e-3, .inf, true, ~, \"\", x y, {}, [], {k: [a, {b: c}]}]\n"
      "nested:\n  \"k: v\": {\"#\": \"-\"}\n";
  const Node a = parse_yaml(text, "a.yaml");
  const std::string emitted = to_yaml(a);
  Node b;
  ASSERT_NO_THROW(b = parse_yaml(emitted, "b.yaml")) << emitted;
  expect_same_tree(a, b);
  EXPECT_EQ(to_json(a), to_json(b));
}

}  // namespace
}  // namespace exo::io

// io/json: trees to JSON and strict JSON back, through nlohmann/json.
#include "io/json.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "io/yaml.h"

namespace exo::io {
namespace {

Node scalar(const std::string& t, bool quoted = false) { return Node::make_scalar(t, quoted, {}, ""); }

TEST(Json, WritesTypesAndEscapes) {
  Node m = Node::make_map({}, "");
  m.set("s", scalar("a\"b\n\x01", true));
  m.set("quoted_number", scalar("12", true));
  m.set("b", scalar("true"));
  m.set("int", scalar("-42"));
  m.set("seed", integer_node(std::uint64_t{18446744073709551615ull}));
  m.set("lr", scalar("3e-4"));
  m.set("ten_digits", number_node(1.183456789012));
  m.set("inf", scalar(".inf"));
  m.set("null", Node::make_null({}, ""));
  Node seq = Node::make_sequence({}, "");
  seq.push_back(scalar("1"));
  seq.push_back(scalar("x", true));
  m.set("list", seq);
  EXPECT_EQ(to_json(m),
            "{\"s\":\"a\\\"b\\n\\u0001\",\"quoted_number\":\"12\",\"b\":true,\"int\":-42,\"seed\":18446744073709551615,"
            "\"lr\":0.0003,\"ten_digits\":1.183456789,\"inf\":\".inf\",\"null\":null,\"list\":[1,\"x\"]}");
  EXPECT_EQ(to_json(seq, 2), "[\n  1,\n  \"x\"\n]");
  EXPECT_EQ(to_json(Node::make_map({}, ""), 2), "{}");
}

/* What to_json writes, parse_json reads back to the same tree (and the same text again). */
TEST(Json, RoundTrips) {
  const Node a = parse_yaml("k: {list: [1, -2.5e-3, x, 'q *x &y', true, null], n: 3, deep: {e: {}}}\n", "a.yaml");
  const std::string text = to_json(a, 2);
  const Node b = parse_json(text, "b.json");
  EXPECT_EQ(to_json(b, 2), text);
  EXPECT_EQ(b.find_path("k.list")->items()[3].as_string(), "q *x &y");
  EXPECT_EQ(b.find_path("k.list")->items()[1].path(), "k.list[1]");
  EXPECT_DOUBLE_EQ(b.find_path("k.list")->items()[1].as_double(), -2.5e-3);
  EXPECT_TRUE(b.find_path("k.list")->items()[3].quoted());
  EXPECT_EQ(b.find_path("k.n")->as_int(), 3);
}

/* The lock file's old failure: a quoted string with " *x" in it, read by the YAML reader with its anchor check,
   made load_lock see nothing. JSON text is read as JSON. */
TEST(Json, StringsThatLookLikeYamlAliasesAreJustStrings) {
  const Node n = parse_json("{\"title\": \"Gait rehab *with* an &exoskeleton\", \"k\": \"a: b # c\"}", "lock");
  EXPECT_EQ(n.at("title").as_string(), "Gait rehab *with* an &exoskeleton");
  EXPECT_EQ(n.at("k").as_string(), "a: b # c");
}

void expect_error(const std::string& text, const std::string& part) {
  try {
    parse_json(text, "f.json");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("f.json", 0), 0u) << e.what();
    EXPECT_LT(std::string(e.what()).size(), 400u) << "an error quotes no more than its token";
  }
}

TEST(Json, IsStrict) {
  expect_error("{\"a\": 1,}", "not valid JSON");
  expect_error("{\"a\": 1} // comment", "not valid JSON");
  expect_error("a: 1\n", "not valid JSON");
  expect_error("{\"a\": NaN}", "not valid JSON");
  expect_error("[1, 2", "not valid JSON");
  expect_error("", "not valid JSON");
  expect_error("{\"a\": \"\xff\"}", "not valid JSON");
  expect_error("{\"a\": 1, \"a\": 2}", "a: duplicate key");
  expect_error("{\"x\": {\"a\": 1, \"a\": 2}}", "x.a: duplicate key");
}

TEST(Json, ErrorsGiveLineAndColumn) {
  expect_error("{\n  \"a\": 1,\n  \"b\": ?\n}", "f.json:3:");
}

/* 200,000 nested arrays: an error naming the depth, never a stack overflow; 500 levels are fine */
TEST(Json, DeepNestingIsAnErrorNotACrash) {
  expect_error(std::string(200000, '[') + std::string(200000, ']'), "nested deeper than 512 levels");
  EXPECT_TRUE(parse_json(std::string(500, '[') + std::string(500, ']'), "ok.json").is_sequence());
}

}  // namespace
}  // namespace exo::io

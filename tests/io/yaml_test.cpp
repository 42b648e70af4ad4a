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

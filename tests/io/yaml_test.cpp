#include "io/yaml.h"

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
  EXPECT_EQ(to_json(a), to_json(b));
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

// Flat state blocks: what a StateWriter writes a StateReader reads back value for value, and every mismatch of
// tag, version, length or range is an InputError naming the block, never a read past the end.
#include "core/state_vector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "testing/error_of.h"

namespace exo {
namespace {

std::vector<double> nested() {
  std::vector<double> v;
  StateWriter w(v);
  const std::size_t outer = w.begin(7, 1);
  w.put_int(-42);
  w.put_bool(true);
  const std::size_t inner = w.begin(8, 2);
  w.put(std::vector<double>{0.1, -0.0, 1e300});
  w.end(inner);
  w.put(2.5);
  w.end(outer);
  return v;
}

TEST(StateVector, NestedBlocksReadBackExactly) {
  const std::vector<double> v = nested();
  ASSERT_EQ(v.size(), 3u + 2 + 3 + 3 + 1);
  EXPECT_EQ(v[2], 9.0);  // the outer block's length: everything after its header
  StateReader all(v, "state");
  StateReader r = all.block(7, 1, "outer");
  EXPECT_EQ(all.remaining(), 0u);
  EXPECT_EQ(r.get_int("n", -100, 100), -42);
  EXPECT_TRUE(r.get_bool("flag"));
  StateReader in = r.block(8, 2, "inner");
  const std::span<const double> x = in.get(3);
  EXPECT_EQ(x[0], 0.1);
  EXPECT_TRUE(std::signbit(x[1]));
  EXPECT_EQ(x[2], 1e300);
  in.expect_end();
  EXPECT_EQ(r.get_finite("x"), 2.5);
  r.expect_end();
}

TEST(StateVector, MismatchesAreInputErrorsNamingTheBlock) {
  const std::vector<double> v = nested();
  auto read = [](std::vector<double> s) {
    StateReader all(s, "state");
    StateReader r = all.block(7, 1, "outer");
    r.get_int("n", -100, 100);
    r.get_bool("flag");
    StateReader in = r.block(8, 2, "inner");
    in.get(3);
    in.expect_end();
    r.get_finite("x");
    r.expect_end();
    all.expect_end();
  };
  EXPECT_EQ(testing::error_of([&] { read(v); }), "");
  std::vector<double> tag = v;
  tag[0] = 6;
  EXPECT_EQ(testing::error_of([&] { read(tag); }), "state: outer block: not found (another state layout)");
  std::vector<double> version = v;
  version[6] = 3;  // the inner block's version
  EXPECT_EQ(testing::error_of([&] { read(version); }), "state: outer: inner block: expected version 2, got 3");
  std::vector<double> longer = v;
  longer[2] = 10;  // claims one value more than there is
  EXPECT_EQ(testing::error_of([&] { read(longer); }), "state: outer block: length 10 does not fit the 9 values left");
  std::vector<double> extra = v;
  extra.push_back(0);
  EXPECT_EQ(testing::error_of([&] { read(extra); }), "state: 1 values too many");
  EXPECT_EQ(testing::error_of([&] { read({}); }), "state: outer block: missing (0 values left)");
  std::vector<double> range = v;
  range[3] = 101;
  EXPECT_EQ(testing::error_of([&] { read(range); }), "state: outer: n: expected an integer in [-100, 100], got 101");
  std::vector<double> flag = v;
  flag[4] = 0.5;
  EXPECT_EQ(testing::error_of([&] { read(flag); }), "state: outer: flag: expected an integer in [0, 1], got 0.5");
  std::vector<double> nan = v;
  nan.at(nan.size() - 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(testing::error_of([&] { read(nan); }), "state: outer: x is not finite");
  /* a shorter inner block: the reader stops at its end instead of reading the outer block's value */
  std::vector<double> shorter = v;
  shorter[7] = 2;
  EXPECT_NE(testing::error_of([&] { read(shorter); }), "");
}

}  // namespace
}  // namespace exo

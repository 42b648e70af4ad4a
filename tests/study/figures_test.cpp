// The sweep figure from sweep.json trees: a PNG and an SVG for an enabled sweep (points in rank order, the
// pathological line, the selected and paper marks) and for a disabled one (a text label only), and a tree of the
// wrong shape refused naming the key.
#include "study/figures.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/json.h"
#include "testing/error_of.h"
#include "testing/scratch_dir.h"

namespace exo::study {
namespace {

/* `diss` as JSON ("7.25", or "null" for a point without a result) */
std::string point(const std::string& label, const std::string& weights, int rank, const std::string& diss) {
  return "{\"label\": \"" + label + "\", \"weights\": " + weights + ", \"rank\": " + std::to_string(rank) +
         ", \"dissimilarity\": {\"mean\": " + diss +
         ", \"sd\": 0.4, \"n\": 3}, \"mse\": {\"mean\": 1, \"sd\": 0.1, \"n\": 3}, \"mae\": {\"mean\": 2, \"sd\": 0.1, "
         "\"n\": 3}, \"falls\": {\"total\": 0, \"rollouts\": 30}, \"speed\": {\"mean\": 1.1, \"sd\": null, \"n\": 3}, "
         "\"seeds\": []}";
}

/* three points written out of rank order: p02 is best, then p03, then p01 */
std::string sweep_json(const std::string& d1 = "12.5", const std::string& d2 = "7.25", const std::string& d3 = "9") {
  return R"({"enabled": true, "alignment": "time", "selection": "lowest", "total_steps": 1000,
  "seeds": [1, 2, 3], "validation": {"episodes": 2, "duration": 5},
  "reference": {"pathological": {"dissimilarity": {"mean": 14.3, "sd": 0.2}, "mse": {"mean": 1.1, "sd": 0.01},
    "mae": {"mean": 2.1, "sd": 0.01}, "falls": 0, "rollouts": 10, "speed": 1.1}},
  "points": [)" + point("p01", R"({"velocity": 0, "grf": 0, "limit": 0, "disc": 10})", 3, d1) + ", " +
         point("p02", R"({"velocity": 10, "grf": -3, "limit": 0, "disc": 10})", 1, d2) + ", " +
         point("p03", R"({"velocity": 10, "grf": -3, "limit": -0.1, "disc": 10})", 2, d3) + R"(],
  "selected": {"label": "p02", "weights": {"velocity": 10, "grf": -3, "limit": 0, "disc": 10}},
  "paper": {"weights": {"velocity": 10, "grf": -3, "limit": -0.1, "disc": 10}, "label": "p03"}})";
}

bool is_png(const std::string& bytes) { return bytes.rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

TEST(SweepFigure, RankedPointsAsPngAndSvg) {
  exo::testing::ScratchDir dir;
  const Node summary = make_sweep_figure(io::parse_json(sweep_json(), "sweep.json"), dir.file("fig"));
  EXPECT_EQ(summary.at("points").as_int(), 3);
  EXPECT_EQ(io::list_files(dir.file("fig")), (std::vector<std::string>{"sweep.png", "sweep.svg"}))
      << "both figures, no temp file left";
  EXPECT_TRUE(is_png(io::read_file(dir.file("fig/sweep.png"))));
  const std::string svg = io::read_file(dir.file("fig/sweep.svg"));
  ASSERT_NE(svg.find("<svg"), std::string::npos);
  /* the tics are the weights, best first */
  const std::size_t best = svg.find("v10 g-3 l0 d10"), second = svg.find("v10 g-3 l-0.1 d10"),
                    third = svg.find("v0 g0 l0 d10");
  ASSERT_NE(best, std::string::npos) << svg;
  ASSERT_NE(second, std::string::npos);
  ASSERT_NE(third, std::string::npos);
  EXPECT_LT(best, second);
  EXPECT_LT(second, third);
  EXPECT_NE(svg.find("pathological (no exoskeleton)"), std::string::npos);
  EXPECT_NE(svg.find("selected"), std::string::npos);
  EXPECT_NE(svg.find("paper's weights"), std::string::npos);
  EXPECT_NE(svg.find("3 training seeds per point"), std::string::npos);
}

TEST(SweepFigure, ADisabledSweepIsATextLabelOnly) {
  exo::testing::ScratchDir dir;
  const Node off = io::parse_json(R"({"enabled": false, "reason": "sweep.enabled is false in this profile"})",
                                  "sweep.json");
  const Node summary = make_sweep_figure(off, dir.path().string());
  EXPECT_FALSE(summary.at("enabled").as_bool());
  EXPECT_TRUE(is_png(io::read_file(dir.file("sweep.png"))));
  const std::string svg = io::read_file(dir.file("sweep.svg"));
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("No reward-weight sweep was run in this profile."), std::string::npos) << svg;
  /* no data, no axes: nothing of the enabled chart's */
  EXPECT_EQ(svg.find("pathological"), std::string::npos);
  EXPECT_EQ(svg.find("dissimilarity"), std::string::npos);
}

TEST(SweepFigure, PointsWithoutAResultAreSaidNotDrawn) {
  exo::testing::ScratchDir dir;
  const Node summary = make_sweep_figure(io::parse_json(sweep_json("null", "null", "null"), "sweep.json"),
                                         dir.path().string());
  EXPECT_EQ(summary.at("points").as_int(), 0);
  const std::string svg = io::read_file(dir.file("sweep.svg"));
  EXPECT_NE(svg.find("No point of the reward-weight sweep has a finite validation dissimilarity."), std::string::npos);
  EXPECT_EQ(svg.find("v10 g-3 l0 d10"), std::string::npos) << "no chart";
}

TEST(SweepFigure, AWrongShapeIsRefusedByKeyAndWritesNothing) {
  exo::testing::ScratchDir dir;
  std::string text = sweep_json();
  text.replace(text.find("\"rank\": 1"), 9, "\"rank\": \"first\"");
  const Node bad = io::parse_json(text, "sweep.json");
  const std::string e = exo::testing::error_of([&] { make_sweep_figure(bad, dir.path().string()); });
  EXPECT_NE(e.find("sweep.json:"), std::string::npos) << e;
  EXPECT_NE(e.find("points[1].rank: expected an integer"), std::string::npos) << e;
  const Node no_points = io::parse_json(R"({"enabled": true})", "sweep.json");
  EXPECT_NE(exo::testing::error_of([&] { make_sweep_figure(no_points, dir.path().string()); })
                .find("points: missing key"),
            std::string::npos);
  EXPECT_FALSE(io::file_exists(dir.file("sweep.png")));
  EXPECT_FALSE(io::file_exists(dir.file("sweep.svg")));
}

}  // namespace
}  // namespace exo::study

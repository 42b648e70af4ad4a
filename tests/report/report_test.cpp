// The report documents take hostile text literally: a title with a newline, a `# heading`, an `<img onerror=...>`
// or Markdown emphasis and links goes into report.md as text, not as Markdown or HTML.
#include "report/report.h"

#include <gtest/gtest.h>

#include <sstream>

namespace exo::report {
namespace {

TEST(MarkdownEscape, TextStaysText) {
  EXPECT_EQ(markdown_escape("plain words 12"), "plain words 12");
  EXPECT_EQ(markdown_escape("a\n# heading"), "a # heading");  // no line break, so no heading
  EXPECT_EQ(markdown_escape("# x"), "\\# x");
  EXPECT_EQ(markdown_escape("- x"), "\\- x");
  EXPECT_EQ(markdown_escape("12. x"), "12\\. x");
  EXPECT_EQ(markdown_escape("2026-12-17 v1.2"), "2026-12-17 v1.2");
  EXPECT_EQ(markdown_escape("<img src=x onerror=alert(1)>"), "&lt;img src=x onerror=alert\\(1\\)&gt;");
  EXPECT_EQ(markdown_escape("*bold* [link](http://x) `code` a|b"), "\\*bold\\* \\[link\\]\\(http://x\\) \\`code\\` a\\|b");
  EXPECT_EQ(markdown_escape("back\\slash & amp"), "back\\\\slash &amp; amp");
}

TEST(MarkdownEscape, CodeBlockFenceOutgrowsTheText) {
  EXPECT_EQ(markdown_code_block("a: 1\n", "yaml"), "```yaml\na: 1\n```\n");
  const std::string nasty = "x: \"````\"\n";
  const std::string block = markdown_code_block(nasty, "yaml");
  EXPECT_EQ(block.rfind("`````yaml\n", 0), 0u) << block;
  EXPECT_NE(block.find(nasty), std::string::npos);
}

TEST(RenderMarkdown, AHostileTitleCannotInjectMarkdownOrHtml) {
  ReportInputs in;
  in.title = "Gait rehab\n# injected heading\n<img src=x onerror=alert(1)> *with* [x](y)";
  in.profile = "paper";
  in.config_yaml = "report: {title: \"```\"}\n";
  const std::string md = render_markdown(in);
  std::istringstream lines(md);
  std::string first;
  std::getline(lines, first);
  EXPECT_EQ(first.rfind("# Gait rehab ", 0), 0u) << first;  // one heading line, the rest of the title on it
  for (std::string l; std::getline(lines, l);) EXPECT_NE(l.rfind("# injected", 0), 0u) << l;
  EXPECT_EQ(md.find("<img"), std::string::npos) << md;
  EXPECT_EQ(md.find("*with*"), std::string::npos) << md;
  EXPECT_NE(md.find("````yaml\nreport: {title: \"```\"}\n````\n"), std::string::npos) << md;
}

}  // namespace
}  // namespace exo::report

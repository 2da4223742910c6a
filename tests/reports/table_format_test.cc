// Number formatting of the tables (reports/html_format.h; issue 13, item 4).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reports/html_format.h"
#include "reports/report.h"
#include "tests/reports/report_test_utilities.h"

namespace fbv::reports {
namespace {

constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(TableFormatTest, NoLimitInsteadOfDblMax) {
  EXPECT_EQ(FormatRounded(kMax, Rounding::kDown), "no limit");
  EXPECT_EQ(FormatRounded(kInf, Rounding::kDown), "no limit");
  EXPECT_EQ(FormatRounded(kMax, Rounding::kNearest), "no limit");
  EXPECT_EQ(FormatApprox(kMax), "no limit");
  EXPECT_EQ(FormatRounded(kInf, Rounding::kUp), "inf");  // an upper bound that is unbounded
  EXPECT_EQ(FormatEnclosure(2.5, kMax), "[2.5, inf]");
  EXPECT_EQ(FormatEnclosure(-kMax, 1.0), "[-inf, 1]");
  EXPECT_EQ(FormatSignificant(kMax, 4, Rounding::kDown), "no limit");
  for (double v : {kMax, kInf})
    for (Rounding r : {Rounding::kDown, Rounding::kNearest, Rounding::kUp}) {
      EXPECT_EQ(FormatRounded(v, r).find("1.79769e+308"), std::string::npos);
      EXPECT_EQ(FormatSignificant(v, 6, r).find("e+308"), std::string::npos);
    }
  EXPECT_EQ(FormatApprox(kInf), "inf");
  EXPECT_EQ(FormatApprox(1.5), "1.5");
}

TEST(TableFormatTest, SignificantDigitsAreConsistent) {
  EXPECT_EQ(FormatSignificant(0.25, 4, Rounding::kNearest), "0.2500");
  EXPECT_EQ(FormatSignificant(0.0081, 4, Rounding::kNearest), "0.008100");
  EXPECT_EQ(FormatSignificant(1.4e9, 4, Rounding::kNearest), "1.400e+09");
  EXPECT_EQ(FormatSignificant(5.4e-8, 3, Rounding::kNearest), "5.40e-08");
  EXPECT_EQ(FormatSignificant(2.0, 3, Rounding::kNearest), "2.00");
  EXPECT_EQ(FormatSignificant(0.0, 3, Rounding::kNearest), "0.00");
  EXPECT_EQ(FormatSignificant(-0.5, 2, Rounding::kNearest), "-0.50");
  // Directed rounding stays directed: 1/3 down and up at 4 digits.
  EXPECT_EQ(FormatSignificant(1.0 / 3.0, 4, Rounding::kDown), "0.3333");
  EXPECT_EQ(FormatSignificant(1.0 / 3.0, 4, Rounding::kUp), "0.3334");
  EXPECT_EQ(FormatSignificant(2.0 / 3.0, 4, Rounding::kDown), "0.6666");
  // Every finite value of a column gets exactly the digits asked for.
  for (double v : {1.0, 12.5, 0.000123, 98765.4, 3e-12}) {
    const std::string s = FormatSignificant(v, 5, Rounding::kNearest);
    int digits = 0;
    bool started = false;
    for (char c : s.substr(0, s.find('e'))) {
      if (c >= '1' && c <= '9') started = true;
      if (started && c >= '0' && c <= '9') ++digits;
    }
    EXPECT_EQ(digits, 5) << s;
  }
  EXPECT_EQ(PadSignificant("abc", 4), "abc");
  EXPECT_EQ(PadSignificant("120", 4), "120.0");
}

TEST(TableFormatTest, InputsEchoedAsTyped) {
  // The tight enclosure of 0.8 (one ulp wide) reads back as 0.8, not [0.799999, 0.800001].
  const double below = 0.79999999999999993, above = 0.80000000000000004;  // the doubles around 4/5
  EXPECT_EQ(FormatTyped(below, above), "0.8");
  EXPECT_EQ(FormatTyped(std::nextafter(0.1, 0.0), 0.1), "0.1");  // 0.1 (the double) is above 1/10
  EXPECT_EQ(FormatTyped(0.25, 0.25), "0.25");
  EXPECT_EQ(FormatTyped(0.85, 0.85), "0.85");
  // Wide enclosures (computed quantities) stay enclosures.
  EXPECT_EQ(FormatTyped(0.79, 0.81), FormatEnclosure(0.79, 0.81));
}

TEST(TableFormatTest, CellsAreNotBrokenInsideWords) {
  // "quan ntit y", "REF UTE D": table cells may wrap between words only, verdicts not at all.
  const std::string html = RenderHtml(test::LoadFixture("certify_e1_certified.json"));
  const std::string style = html.substr(0, html.find("</style>"));
  EXPECT_EQ(style.find("overflow-wrap: anywhere"), std::string::npos);
  EXPECT_EQ(style.find("word-break: break-all"), std::string::npos);
  EXPECT_NE(style.find("th, td {"), std::string::npos);
  EXPECT_NE(style.find("overflow-wrap: break-word; word-break: normal; hyphens: manual;"), std::string::npos);
  EXPECT_NE(style.find(".verdict, .verdict-word, td.verdict { white-space: nowrap; }"), std::string::npos);
  EXPECT_NE(style.find("thead th { white-space: nowrap; }"), std::string::npos);
}

TEST(TableFormatTest, MarkdownParametersEchoTheTypedInputs) {
  nlohmann::json doc = test::LoadFixture("certify_e1_certified.json");
  // S = 0.8 as the main job stores it: the tight enclosure of the decimal.
  doc["parameters"]["S"] = {{"lo", 0.79999999999999993}, {"hi", 0.80000000000000004}};
  doc["parameters"]["ebar"] = {{"lo", 0.79999999999999993}, {"hi", 0.80000000000000004}};  // computed: stays an enclosure
  const std::string md = RenderMarkdown(doc);
  EXPECT_NE(md.find("| S | S | 0.8 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| S | S | \\[0.799999"), std::string::npos) << md;
  EXPECT_NE(md.find("| ebar | ē | \\[0.799999, 0.800001\\] |"), std::string::npos) << md;
}

}  // namespace
}  // namespace fbv::reports

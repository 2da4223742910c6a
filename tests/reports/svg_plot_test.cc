// Tests of the SVG plotting module (reports/svg_plot.h) and the radii picture (svg_radii.h).
#include "reports/svg_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reports/svg_radii.h"
#include "tests/reports/report_test_utilities.h"

namespace fbv::reports {
namespace {

using test::Count;
using test::IsWellFormed;

PlotSpec LinePlot() {
  PlotSpec p;
  p.id = "t";
  p.title = "x(t)";
  p.x.label = "t";
  p.y.label = "‖x‖";
  PlotSeries s;
  s.label = "mean";
  for (int i = 0; i <= 10; ++i) {
    s.x.push_back(i);
    s.y.push_back(std::exp(-0.3 * i));
  }
  p.series.push_back(s);
  return p;
}

TEST(SvgPlotTest, LinearTicksAreNiceAndCoverTheRange) {
  EXPECT_EQ(LinearTicks(0, 1), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  const auto t = LinearTicks(-0.3, 2.7, 6);
  ASSERT_EQ(t.size(), 6u);  // step 0.5: 0, 0.5, ..., 2.5
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 2.5);
  EXPECT_TRUE(LinearTicks(1, 1).empty());
  EXPECT_TRUE(LinearTicks(0, std::numeric_limits<double>::infinity()).empty());
}

TEST(SvgPlotTest, LogTicksArePowersOfTenOrOneTwoFive) {
  const auto t = LogTicks(1e-3, 10);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t[0], 1e-3);
  EXPECT_DOUBLE_EQ(t[4], 10);
  EXPECT_EQ(LogTicks(2, 9), (std::vector<double>{2, 5}));
  EXPECT_LE(LogTicks(1e-30, 1e30).size(), 9u);  // thinned
  EXPECT_TRUE(LogTicks(0, 1).empty());
}

TEST(SvgPlotTest, FormatsCoordinatesAndTicks) {
  EXPECT_EQ(SvgNumber(12.5), "12.5");
  EXPECT_EQ(SvgNumber(3), "3");
  EXPECT_EQ(SvgNumber(-0.001), "0");
  EXPECT_EQ(SvgNumber(NAN), "0");
  EXPECT_EQ(FormatTick(0.001), "0.001");
  EXPECT_EQ(FormatTick(1e-6), "1e-06");
  EXPECT_EQ(FormatTick(2.5), "2.5");
  EXPECT_EQ(FormatTick(1e-17), "1e-17");
}

TEST(SvgPlotTest, LinePlotIsWellFormedAndDeterministic) {
  const std::string svg = RenderSvgPlot(LinePlot());
  EXPECT_TRUE(IsWellFormed(svg));
  EXPECT_EQ(svg, RenderSvgPlot(LinePlot()));
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(Count(svg, "<polyline"), 1);
  EXPECT_NE(svg.find("<title>x(t)</title>"), std::string::npos);
  EXPECT_NE(svg.find("clip-path=\"url(#t-clip)\""), std::string::npos);
  EXPECT_NE(svg.find(">mean</text>"), std::string::npos);  // legend
  EXPECT_EQ(svg.find("no data"), std::string::npos);
}

TEST(SvgPlotTest, NonFiniteAndNonPositiveOnLogAxisBreakTheLine) {
  PlotSpec p = LinePlot();
  p.series[0].y[4] = NAN;
  EXPECT_EQ(Count(RenderSvgPlot(p), "<polyline"), 2);
  p.y.log = true;
  p.series[0].y[7] = -1.0;
  EXPECT_EQ(Count(RenderSvgPlot(p), "<polyline"), 3);
  EXPECT_TRUE(IsWellFormed(RenderSvgPlot(p)));
}

TEST(SvgPlotTest, LogAxisWidensToWholeDecades) {
  PlotSpec p = LinePlot();  // y from exp(-3) = 0.0498 to 1
  p.y.log = true;
  const std::string svg = RenderSvgPlot(p);
  EXPECT_NE(svg.find(">0.01</text>"), std::string::npos);
  EXPECT_NE(svg.find(">1</text>"), std::string::npos);
}

TEST(SvgPlotTest, EmptyPlotSaysNoData) {
  PlotSpec p;
  p.id = "empty";
  const std::string svg = RenderSvgPlot(p);
  EXPECT_NE(svg.find("no data"), std::string::npos);
  EXPECT_TRUE(IsWellFormed(svg));
}

TEST(SvgPlotTest, BandScatterRulesAndSpansAreDrawn) {
  PlotSpec p = LinePlot();
  PlotSeries band;
  band.kind = SeriesKind::kBand;
  band.x = p.series[0].x;
  for (double y : p.series[0].y) {
    band.y.push_back(y * 0.5);
    band.y_upper.push_back(y * 1.5);
  }
  p.series.push_back(band);
  PlotSeries dots;
  dots.kind = SeriesKind::kScatter;
  dots.x = {1, 2, 3};
  dots.y = {0.5, 0.4, 0.3};
  p.series.push_back(dots);
  PlotSeries cross = dots;
  cross.marker = Marker::kCross;
  cross.x = {4};
  cross.y = {0.2};
  p.series.push_back(cross);
  p.rules.push_back({false, 0.25, "w̄", "#d62728", false});
  p.spans.push_back({2, 5, "annulus"});
  const std::string svg = RenderSvgPlot(p);
  EXPECT_TRUE(IsWellFormed(svg));
  EXPECT_EQ(Count(svg, "class=\"band\""), 1);
  EXPECT_EQ(Count(svg, "<circle"), 3);
  EXPECT_EQ(Count(svg, "class=\"rule\""), 1);
  EXPECT_EQ(Count(svg, "class=\"span\""), 1);
  EXPECT_NE(svg.find(">annulus</text>"), std::string::npos);
}

TEST(SvgPlotTest, PointsLandInsideThePlotArea) {
  PlotSpec p = LinePlot();
  p.series[0].kind = SeriesKind::kScatter;
  p.series[0].label.clear();  // no legend marker (it sits below the plot area)
  const std::string svg = RenderSvgPlot(p);
  for (auto pos = svg.find("<circle cx=\""); pos != std::string::npos; pos = svg.find("<circle cx=\"", pos + 1)) {
    const double cx = std::stod(svg.substr(pos + 12));
    const double cy = std::stod(svg.substr(svg.find("cy=\"", pos) + 4));
    EXPECT_GE(cx, 72.0);
    EXPECT_LE(cx, 640.0 - 24.0);
    EXPECT_GE(cy, 34.0);
    EXPECT_LE(cy, 360.0 - 48.0);
  }
}

TEST(SvgPlotTest, EscapesLabels) {
  PlotSpec p = LinePlot();
  p.title = "<script>&\"'";
  p.x.label = "a<b";
  p.series[0].label = "</text><script>";
  p.series[0].color = "\"><script>";
  const std::string svg = RenderSvgPlot(p);
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_NE(svg.find("&lt;script&gt;&amp;&quot;&#39;"), std::string::npos);
  EXPECT_TRUE(IsWellFormed(svg));
}

TEST(SvgRadiiTest, DrawsLogScaledCirclesAndTheAnnulus) {
  RadiiSpec spec;
  spec.id = "r";
  spec.radii = {{"S", 1.14, "1.14"}, {"S*", 3.0, "≤ 3"}, {"s", 0.4, "0.4"}, {"s*", 0.0012, "≥ 0.0012"},
                {"bad", NAN, "nan"}};
  spec.annulus = std::make_pair(0.0006, 3.0);
  const std::string svg = RenderSvgRadii(spec);
  EXPECT_TRUE(IsWellFormed(svg));
  EXPECT_EQ(Count(svg, "class=\"radius\""), 4);
  EXPECT_EQ(Count(svg, "class=\"annulus\""), 1);
  EXPECT_NE(svg.find("bad = nan (not drawn)"), std::string::npos);
  EXPECT_NE(svg.find("log10(r): not to scale"), std::string::npos);
  EXPECT_NE(svg.find("S* = ≤ 3"), std::string::npos);
  EXPECT_EQ(svg, RenderSvgRadii(spec));
}

TEST(SvgRadiiTest, LinearScaleWhenRadiiAreClose) {
  RadiiSpec spec;
  spec.id = "r";
  spec.radii = {{"S", 1.0, "1"}, {"s", 0.4, "0.4"}};
  const std::string svg = RenderSvgRadii(spec);
  EXPECT_NE(svg.find("to scale)"), std::string::npos);
  // r = 1 maps to the full radius h/2 - 22 = 148 px, r = 0.4 to 59.2 px.
  EXPECT_NE(svg.find("r=\"148\""), std::string::npos);
  EXPECT_NE(svg.find("r=\"59.2\""), std::string::npos);
}

}  // namespace
}  // namespace fbv::reports

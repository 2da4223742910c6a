// The phase-plane picture (reports/svg_phase.h) and the radius axis (reports/svg_radii.h).
#include "reports/svg_phase.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <filesystem>

#include "clf/problem_file.h"
#include "clf/registry.h"
#include "reports/svg_radii.h"
#include "tests/reports/report_test_utilities.h"
#include "tests/test_utilities/problem_texts.h"

namespace fbv::reports {
namespace {

using fbv::test::kPendulum;

using test::Count;
using test::IsWellFormed;


void Save(const std::string& name, const std::string& svg) {
  const std::filesystem::path dir = std::filesystem::path(FBV_BINARY_DIR) / "test_output";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << svg;
}

TEST(SvgPhaseTest, TwoDimensionalProblemWholePlane) {
  const auto p = clf::LoadProblemText(kPendulum, "pendulum.yaml");
  PhaseSliceRequest r;
  r.grid = 31;
  r.Lhat = 0.5;
  r.balls = {{"B_s", 0.4, "#2e7d32"}, {"B_S", 1.0, "#1f5fa8"}, {"B_Rc", 1.2, "#555555", true}};
  r.boxes = {{"counterexample", {0.30, -0.21}, {0.31, -0.20}}};
  r.trajectories = {{"run 1", {{1.0, 0.0}, {0.8, -0.3}, {0.5, -0.4}, {0.2, -0.2}}}};
  r.names = {"x1", "x2"};
  const PhasePlaneData d = SamplePhasePlane(*p, r);
  ASSERT_EQ(d.nx, 31);
  ASSERT_EQ(d.L.size(), 31u * 31u);
  EXPECT_DOUBLE_EQ(d.x_min, -1.2 * 1.15);
  // The centre node is the origin: L = 0 there, and L matches the expression at a corner.
  EXPECT_DOUBLE_EQ(d.L[15 * 31 + 15], 0.0);
  const double x = d.x_max, y = d.y_max;
  EXPECT_NEAR(d.L[30 * 31 + 30], x * x + x * y + y * y, 1e-12);
  // w at (x1, x2) = (0.5, 0): gradient (1, 0.5), f = (0, -0.5 sin 0.5 + u): w = max_u -(0.5 (-0.5 sin 0.5 + u))
  // = 0.25 sin(0.5) + 0.5 (u = -1): positive. Check one node near it by the same formula.
  for (int a = 0; a < d.nx; ++a) {
    const double xa = d.x_min + (d.x_max - d.x_min) * a / (d.nx - 1);
    const double gx = 2 * xa, gy = xa;  // at x2 = 0
    const double expect = -(std::min(gy * (-0.5 * std::sin(xa) - 1), gy * (-0.5 * std::sin(xa) + 1)) + gx * 0.0);
    EXPECT_NEAR(d.w[15 * 31 + a], expect, 1e-12) << a;
  }
  const std::string svg = RenderSvgPhase(d);
  EXPECT_TRUE(IsWellFormed(svg));
  EXPECT_EQ(Count(svg, "<svg"), 1);
  EXPECT_EQ(Count(svg, "class=\"ball\""), 3);
  EXPECT_EQ(Count(svg, "class=\"box\""), 1);
  EXPECT_EQ(Count(svg, "class=\"trajectory\""), 1);
  EXPECT_EQ(Count(svg, "class=\"level lhat\""), 1);
  EXPECT_GT(Count(svg, "class=\"sublevel\""), 0);
  EXPECT_GT(Count(svg, "class=\"w-positive\""), 0);
  EXPECT_GT(Count(svg, "class=\"w-nonpositive\""), 0);  // w = 0 on the x1 axis... and at the origin
  EXPECT_NE(svg.find("not certified"), std::string::npos);
  EXPECT_NE(svg.find("sampled"), std::string::npos);
  EXPECT_EQ(svg, RenderSvgPhase(d));  // deterministic
  // Through JSON (a saved result) the same picture.
  const auto back = PhasePlaneFromJson(PhasePlaneToJson(d));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(RenderSvgPhase(*back), svg);
  Save("phase_pendulum.svg", svg);
}

TEST(SvgPhaseTest, EndiSliceThroughTheOrigin) {
  const auto p = clf::MakeProblem("endi");
  PhaseSliceRequest r;
  r.i = 0;
  r.j = 1;
  r.fixed = {0.0, 0.0, 0.2, 0.0, 0.0};
  r.grid = 21;
  r.Lhat = 0.3;
  r.balls = {{"B_s", 0.4, "#2e7d32"}, {"B_S", std::sqrt(1.31), "#1f5fa8"}, {"B_small", 0.1, "#000000"}};
  r.boxes = {{"counterexample", {0.1, 0.1, 0.19, -0.01, -0.01}, {0.11, 0.12, 0.21, 0.01, 0.01}}};
  const PhasePlaneData d = SamplePhasePlane(*p, r);
  for (double v : d.L) EXPECT_TRUE(std::isfinite(v));
  EXPECT_NE(d.title.find("slice"), std::string::npos) << d.title;
  const std::string svg = RenderSvgPhase(d);
  EXPECT_TRUE(IsWellFormed(svg));
  // B_small (radius 0.1 < |fixed| = 0.2) misses the slice plane; the other two are circles of
  // radius sqrt(R^2 - 0.04).
  EXPECT_EQ(Count(svg, "class=\"ball\""), 2);
  EXPECT_NE(svg.find("B_small (radius 0.1): misses this slice"), std::string::npos);
  EXPECT_EQ(Count(svg, "class=\"box\""), 1);
  Save("phase_endi_slice.svg", svg);
}

TEST(SvgPhaseTest, RequestForAMainJobResultSlicesThroughTheCounterexample) {
  bounds::CertifyResult r;
  r.n = 3;
  r.m = 2;
  r.S = bounds::Interval(1.0);
  r.s = bounds::Interval(0.4);
  r.quantities.Rc = 1.2;
  r.quantities.Lhat.enclosure = bounds::Interval(0.5, 0.625);
  bounds::DecayViolation v;
  v.x = bounds::Vec{{0.3, -1.5, 0.1}};
  v.norm = v.x.norm();
  r.counterexample = v;
  const PhaseSliceRequest q = PhaseRequestFor(r);
  EXPECT_EQ(q.i, 0);
  EXPECT_EQ(q.j, 1);
  ASSERT_EQ(q.fixed.size(), 3u);
  EXPECT_EQ(q.fixed[2], 0.1);
  ASSERT_TRUE(q.Lhat.has_value());
  EXPECT_EQ(*q.Lhat, 0.625);
  ASSERT_EQ(q.balls.size(), 3u);
  EXPECT_EQ(q.balls[2].name, "B_Rc");
  EXPECT_DOUBLE_EQ(q.half_width, 1.15 * 1.5);  // holds the counterexample
  const auto p = clf::MakeProblem("ni");
  const std::string svg = RenderSvgPhase(SamplePhasePlane(*p, q));
  EXPECT_TRUE(IsWellFormed(svg));
  EXPECT_EQ(Count(svg, "class=\"box\""), 1);
  EXPECT_NE(svg.find("slice x3 = 0.1"), std::string::npos);
  Save("phase_ni_counterexample.svg", svg);
}

TEST(SvgPhaseTest, BadJsonGivesNothingAndBadCoordinatesThrow) {
  EXPECT_FALSE(PhasePlaneFromJson(nlohmann::json::object()).has_value());
  EXPECT_FALSE(PhasePlaneFromJson(nlohmann::json{{"coordinates", {0, 1}}, {"x_range", {0, 1}}, {"y_range", {0, 1}},
                                                 {"nx", 3}, {"ny", 3}, {"L", {1, 2}}})
                   .has_value());
  const auto p = clf::MakeProblem("e1");
  PhaseSliceRequest r;
  r.i = r.j = 0;
  EXPECT_THROW(SamplePhasePlane(*p, r), std::invalid_argument);
}

TEST(SvgRadiusAxisTest, MarkersOnOneAxisNotCircles) {
  RadiiSpec spec;
  spec.id = "ra";
  spec.radii = {{"S", 1.14, "1.14"}, {"S*", 3.0, "≤ 3"}, {"s", 0.4, "0.4"}, {"ŝ", 0.3, "0.3"},
                {"s*", 0.0012, "≥ 0.0012"}, {"bad", NAN, "nan"}};
  spec.annulus = std::make_pair(0.0006, 3.0);
  const std::string svg = RenderSvgRadiusAxis(spec);
  EXPECT_TRUE(IsWellFormed(svg));
  EXPECT_EQ(Count(svg, "<circle"), 0);
  EXPECT_EQ(Count(svg, "class=\"radius\""), 5);  // the class RenderSvgRadii gives its circles
  EXPECT_EQ(Count(svg, "class=\"annulus\""), 1);
  EXPECT_NE(svg.find("bad = nan (not drawn)"), std::string::npos);
  EXPECT_NE(svg.find("log scale"), std::string::npos);
  Save("radius_axis.svg", svg);
}

}  // namespace
}  // namespace fbv::reports

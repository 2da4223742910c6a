// Reproduction of the case study: named setups, metric variants, the fit measure, and a few cells
// under the fitted setup pinned to the numbers of docs/reproduction.md.
#include <gtest/gtest.h>

#include <cmath>

#include "bounds/errors.h"
#include "clf/registry.h"
#include "verify/reproduce.h"

namespace fbv::verify {
namespace {

TEST(ReproduceTest, NamedSetupsAndCanonicalNamesRoundTrip) {
  const std::vector<ReproduceSetup> named = NamedSetups();
  ASSERT_EQ(named.size(), 3u);
  EXPECT_EQ(named[0].name, "documented");
  // The documented default is docs/theory.md 6.3's, and it is ReproduceOptions' default.
  EXPECT_EQ(CanonicalSetupName(named[0]), "random/T20/norm-of-mean/final/ball");
  EXPECT_EQ(CanonicalSetupName(ReproduceOptions{}.setup), CanonicalSetupName(named[0]));
  EXPECT_EQ(CanonicalSetupName(SetupByName("paper-state")), "fixed/T20/norm-of-mean/final/ball");
  for (const ReproduceSetup& s : named) {
    EXPECT_FALSE(s.description.empty()) << s.name;
    EXPECT_EQ(CanonicalSetupName(SetupByName(CanonicalSetupName(s))), CanonicalSetupName(s));
  }
  const ReproduceSetup c = SetupByName("fixed/T40/mean-of-norms/time-average/sphere");
  EXPECT_EQ(c.initial, InitialKind::kFixed);
  EXPECT_EQ(c.T, 40);
  EXPECT_EQ(c.metric.mean, MetricMean::kMeanOfNorms);
  EXPECT_EQ(c.metric.time, MetricTime::kTimeAverage);
  EXPECT_TRUE(c.noise_on_sphere);
  for (const char* bad : {"", "fitted2", "fixed/T0/norm-of-mean/final/ball", "fixed/T40/mean/final/ball",
                          "fixed/40/norm-of-mean/final/ball", "fixed/T40x/norm-of-mean/final/ball",
                          "fixed/T40/norm-of-mean/final/cube", "fixed/T40/norm-of-mean/final"})
    EXPECT_THROW(SetupByName(bad), bounds::UsageError) << bad;
}

TEST(ReproduceTest, MetricVariantsOnHandMadeCurves) {
  // Curves at t = 0, 0.5, 1, 1.5, 2 (delta = 0.5).
  const std::vector<double> nm{4, 3, 2, 1, 0}, sn{1, 1, 1, 1, 1}, mn{5, 4, 3, 2, 2}, sd{0, 1, 2, 3, 4};
  const MetricValue a = EvaluateMetric(nm, sn, mn, sd, {MetricMean::kNormOfMean, MetricTime::kFinal}, 2, 0.5);
  EXPECT_EQ(a.M, 0);
  EXPECT_EQ(a.D, 1);
  const MetricValue b = EvaluateMetric(nm, sn, mn, sd, {MetricMean::kMeanOfNorms, MetricTime::kFinal}, 1, 0.5);
  EXPECT_EQ(b.M, 3);
  EXPECT_EQ(b.D, 2);
  const MetricValue c = EvaluateMetric(nm, sn, mn, sd, {MetricMean::kNormOfMean, MetricTime::kTimeAverage}, 2, 0.5);
  EXPECT_EQ(c.M, 2);  // (4 + 3 + 2 + 1 + 0) / 5
  EXPECT_EQ(c.D, 1);
  const MetricValue d = EvaluateMetric(nm, sn, mn, sd, {MetricMean::kMeanOfNorms, MetricTime::kTimeAverage}, 1, 0.5);
  EXPECT_EQ(d.M, 4);  // (5 + 4 + 3) / 3
  EXPECT_EQ(d.D, 1);
  EXPECT_THROW(EvaluateMetric(nm, sn, mn, sd, {}, 2.5, 0.5), bounds::UsageError);
}

TEST(ReproduceTest, FitMeasureIsTheMedianRelativeError) {
  std::vector<ReproduceCell> cells(3);
  const double ours_M[3] = {1.5, 1.0, 0.0}, ours_D[3] = {2.0, 2.0, 2.0};
  for (int i = 0; i < 3; ++i) {
    cells[i].method = Method::kObc, cells[i].delta = 0.25, cells[i].ebar = 0, cells[i].qbar = 0.01 * i;
    cells[i].has_paper = true, cells[i].paper_M = 1.0, cells[i].paper_D = 1.0;
    cells[i].M = ours_M[i], cells[i].D = ours_D[i];
  }
  const SetupFit fit = MeasureFit(ReproduceSetup{}, cells);
  EXPECT_EQ(fit.cells, 3);
  EXPECT_DOUBLE_EQ(fit.median_rel_error_M, 0.5);  // errors 0.5, 0, 1
  EXPECT_DOUBLE_EQ(fit.median_rel_error_D, 1.0);
  EXPECT_DOUBLE_EQ(fit.score, 1.5);
  EXPECT_EQ(fit.claims, 6);
}

TEST(ReproduceTest, FixedInitialStateRunsAllStartThereAndNeedAStateWithoutAPaperOne) {
  ReproduceOptions o;
  o.deltas = {0.25};
  o.noise_levels = {0.0};
  o.runs = 3;
  o.threads = 1;
  o.setup = SetupByName("fixed/T2/norm-of-mean/final/ball");
  const ReproduceResult r = Reproduce(o);
  ASSERT_EQ(r.cells.size(), 3u);
  for (const ReproduceCell& c : r.cells) {
    EXPECT_NEAR(c.D, 0, 1e-15) << MethodName(c.method);  // three identical noise-free runs
    EXPECT_NEAR(c.mean_norm.front(), std::sqrt(1.31), 1e-15);
  }
  o.problem = "ni";
  EXPECT_THROW(Reproduce(o), bounds::UsageError);
  o.setup.x0 = Vec::Constant(2, 0.5);
  EXPECT_THROW(Reproduce(o), bounds::UsageError);  // wrong dimension
}

/// A few cells under the fitted setup, pinned to docs/reproduction.md. The seed is fixed, so the
/// numbers are deterministic; the relative tolerance 1e-6 only absorbs differences of the last
/// bits between compilers and libm versions (the pinned cells are OBC, DiA and InfC at moderate
/// noise over t_f = 10, runs that stay near the origin, so such differences do not grow).
TEST(ReproduceTest, FittedSetupCellsArePinned) {
  ReproduceOptions o;
  o.deltas = {0.5, 0.25};
  o.noise_levels = {0.0, 0.1};
  o.threads = 2;
  o.keep_curves = false;
  o.setup = SetupByName("fitted");
  const ReproduceResult r = Reproduce(o);
  struct Pin {
    Method method;
    double delta, ebar, qbar, M, D;
  };
  const Pin pins[] = {
      // Numbers of docs/reproduction.md 2 (paper: M / D in the comments).
      {Method::kObc, 0.25, 0.0, 0.0, 0.38594961529348704, 8.890261769771028e-17},  // 0.1963 / 1.8e-6
      {Method::kObc, 0.25, 0.1, 0.1, 0.4140872577585881, 0.04844298185868216},     // 0.1887 / 0.0256
      {Method::kObc, 0.5, 0.0, 0.1, 0.42997590267006053, 0.05244300814680458},     // 0.1939 / 0.0225
      {Method::kDia, 0.25, 0.1, 0.0, 0.47451626136905045, 0.05912880984259635},    // 0.3259 / 0.0556
      {Method::kInfc, 0.25, 0.0, 0.1, 0.5179894109891139, 0.08704591413454749},    // 0.2581 / 0.0812
  };
  for (const Pin& p : pins) {
    const ReproduceCell* cell = nullptr;
    for (const ReproduceCell& c : r.cells)
      if (c.method == p.method && c.delta == p.delta && c.ebar == p.ebar && c.qbar == p.qbar) cell = &c;
    ASSERT_NE(cell, nullptr);
    EXPECT_NEAR(cell->M, p.M, 1e-6 * p.M + 1e-12) << MethodName(p.method) << " " << p.delta << " " << p.ebar << " " << p.qbar;
    EXPECT_NEAR(cell->D, p.D, 1e-6 * p.D + 1e-12) << MethodName(p.method) << " " << p.delta << " " << p.ebar << " " << p.qbar;
  }
}

}  // namespace
}  // namespace fbv::verify

// Table 1 rows against docs/theory.md section 8 (E1-E5 inputs: S = 1, s = 0.4, ehat = qhat = 0.05,
// delta = 0.1, alpha = 0.1; values from 30-digit mpmath there).
#include "bounds/table1.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fbv::bounds {
namespace {

Table1Inputs E4() {
  Table1Inputs in;
  in.delta = Exact(1, 10);
  in.wbar = Exact(15, 100);
  in.LipL = Interval(2.0);
  in.Lipf = Interval(1.0);
  in.Mtilde = Interval(1.0) + sqrt(Interval(2.0));
  in.lhat = Exact(9, 100);
  in.sstar = Exact(15, 100);
  in.Lhatstar = Interval(1.0);
  in.ehat = Exact(1, 20);
  in.qhat = Exact(1, 20);
  in.s = Exact(2, 5);
  in.r = Exact(1, 10);
  in.alpha = Exact(1, 10);
  return in;
}

::testing::AssertionResult Near(const std::optional<Interval>& v, double exact, double rel = 1e-9) {
  if (!v) return ::testing::AssertionFailure() << "no value";
  const double tol = std::abs(exact) * rel;
  if (!(v->lower() <= exact + tol && v->upper() >= exact - tol) ||
      Width(*v) > std::abs(exact) * rel)
    return ::testing::AssertionFailure() << "[" << v->lower() << ", " << v->upper() << "] vs " << exact;
  return ::testing::AssertionSuccess();
}

TEST(Table1Test, ObcRowsMatchTheoryE4) {
  const MethodTable t = CalcTable1("obc", E4());
  EXPECT_TRUE(Near(t.Find("ebar")->paper, 0.001704545455, 1e-9 * 1e3));
  EXPECT_TRUE(Near(t.Find("ebar")->provable, 0.0008928571429, 1e-6));
  EXPECT_TRUE(Near(t.Find("qbar")->provable, 0.01875));
  EXPECT_TRUE(Near(t.Find("qbar_combined")->paper, -0.0421875));
  EXPECT_TRUE(Near(t.Find("delta_euler")->provable, 0.01553300859, 1e-6));
  EXPECT_TRUE(Near(t.Find("chi")->paper, 0.0009375));
  EXPECT_TRUE(Near(t.Find("chi")->provable, 0.0008928571429, 1e-6));
  EXPECT_TRUE(Near(t.Find("NT")->provable, 169.7777778, 1e-6));
  // Combined split (docs/theory.md 3.3): thirds of delta wbar / 8.
  EXPECT_TRUE(Near(t.Find("ebar_combined")->provable, 0.1 * 0.15 / (24 * 2 * 2.1), 1e-9));
  EXPECT_TRUE(Near(t.Find("qbar_combined")->provable, 0.15 / 48, 1e-9));
  const double qc = 0.15 / 48, M = 1 + std::sqrt(2.0);
  EXPECT_TRUE(Near(t.Find("delta_combined")->provable, 0.15 / (12 * 2 * (M + qc)), 1e-9));
  EXPECT_TRUE(Near(t.Find("delta_H3")->provable, 0.09 / (4 * 2 * (M + qc)), 1e-9));
  for (const char* id : {"E11"}) EXPECT_EQ(t.Find("ebar")->errata.front(), id);
}

TEST(Table1Test, DiaReportsP1WithRemark1Numbers) {
  Table1Inputs in = E4();
  in.r = Interval(0.01125);  // r = rbar of docs/theory.md section 8
  const MethodTable t = CalcTable1("dia", in);
  EXPECT_TRUE(Near(t.Find("r")->paper, 0.001875));
  EXPECT_FALSE(t.Find("r")->provable.has_value());
  EXPECT_TRUE(Near(t.Find("delta_min")->paper, 0.6, 1e-9));
  EXPECT_TRUE(Near(t.Find("delta")->paper, 1.77351e-5, 1e-5));
  EXPECT_TRUE(Near(t.Find("rbar")->paper, 0.01125, 1e-9));
  EXPECT_TRUE(Near(t.Find("ebar")->paper, 0.0008928571429, 1e-6));
  EXPECT_NE(t.status.find("no certified (r, delta)"), std::string::npos);
  EXPECT_LT(t.Find("delta")->paper->upper(), t.Find("delta_min")->paper->lower());  // P1
}

TEST(Table1Test, InfcRowsMatchTheoryE4) {
  const MethodTable t = CalcTable1("infc", E4());
  EXPECT_TRUE(Near(t.Find("ebar")->paper, 0.00046875));
  EXPECT_TRUE(Near(t.Find("ebar")->provable, 0.0004464285714, 1e-6));
  EXPECT_TRUE(Near(t.Find("alpha_I2")->provable, 0.06846531969, 1e-6));
  EXPECT_TRUE(Near(t.Find("qbar")->provable, 0.009375));
  EXPECT_FALSE(t.Find("qbar")->paper.has_value());  // E14: c1, c2 undefined
  const double q = 0.009375, M = 1 + std::sqrt(2.0);
  EXPECT_TRUE(Near(t.Find("delta_I3")->provable, 0.15 / (4 * 2 * 1 * (M + q)), 1e-9));
  EXPECT_TRUE(Near(t.Find("delta_I5")->provable, 0.01 * 0.15 / (4 * (M + q) * (M + q)), 1e-9));
  // Offset alpha^2 LipL^2 / 2 = 0.02 > lhat / 8 = 0.01125: alpha = 0.1 is not admissible in E4.
  EXPECT_LT(t.Find("alpha_offset")->provable->upper(), 0.1);
}

TEST(Table1Test, E1HasNoDeltaConstraintFromLipf) {
  Table1Inputs in = E4();
  in.Lipf = Interval(0.0);
  in.Mtilde = Interval(1.0);
  const MethodTable t = CalcTable1("obc", in);
  EXPECT_GT(t.Find("delta_euler")->provable->lower(), 1e300);
  EXPECT_TRUE(Near(t.Find("ebar")->provable, 0.0009375));
  const MethodTable i = CalcTable1("infc", in);
  EXPECT_TRUE(Near(i.Find("ebar")->provable, 0.00046875));
  EXPECT_TRUE(Near(i.Find("delta_I5")->provable, 0.01 * 0.15 / (4 * std::pow(1 + 0.15 / 16, 2)), 1e-9));
}

TEST(Table1Test, UnknownMethodThrows) { EXPECT_THROW(CalcTable1("mpc", E4()), std::invalid_argument); }

}  // namespace
}  // namespace fbv::bounds

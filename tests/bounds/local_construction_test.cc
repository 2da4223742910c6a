// The local sampled-data certificate (bounds/constructions/local, docs/theory.md 10.3 and 10.6):
// E1's closed form, planted violations, determinism, the registry.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "bounds/constructions/local/local_construction.h"
#include "bounds/constructions/registry.h"
#include "tests/bounds/test_problems.h"

namespace fbv::bounds {
namespace {

using local::CertifyLocal;
using local::LocalOptions;
using local::LocalResult;

LocalOptions E1Options(double delta, double ebar) {
  LocalOptions o;
  o.S = Interval(0.8);
  o.s = Interval(0.4);
  o.delta = Interval(delta);
  o.ebar = Interval(ebar);
  o.qbar = Interval(0.0);
  o.max_cells = 20000;
  return o;
}

// docs/theory.md 10.3 "Sanity facts": on the band |x| >= sqrt(ell) the best one-step decrement
// of E1 is 2 delta |x| - delta^2, so a certified gamma is at most 2 delta sqrt(ell) - delta^2,
// and the step certificate holds for delta of the order of sqrt(ell) (not 1e-2 to 1e-3).
TEST(LocalConstruction, E1ClosedFormGamma) {
  const auto p = test::MakeScalarLinear(0.0, "e1");
  for (double delta : {0.05, 0.1, 0.2}) {
    const LocalResult r = CertifyLocal(*p, E1Options(delta, 0.01));
    ASSERT_EQ(r.result.certificate.verdict, Verdict::kCertified)
        << "delta " << delta << ": " << r.result.certificate.reason;
    EXPECT_DOUBLE_EQ(r.c, r.c);
    EXPECT_NEAR(r.c, 0.64, 1e-6);           // sup over B_0.8 of x^2
    EXPECT_NEAR(r.ell_s, 0.16, 1e-3);        // inf over |x| >= 0.4 of x^2
    const double closed = 2.0 * delta * std::sqrt(r.ell) - delta * delta;
    EXPECT_LE(r.gamma, closed + 1e-12) << "delta " << delta;
    EXPECT_GE(r.gamma, 0.5 * closed) << "delta " << delta;
    EXPECT_FALSE(r.table.cells.empty());
  }
}

TEST(LocalConstruction, E1CertifiesDeltaOfOrderSqrtEll) {
  const auto p = test::MakeScalarLinear(0.0, "e1");
  const auto best = local::LargestCertifiedDelta(*p, E1Options(0.01, 0.05), 0.01, 1.0, 6);
  ASSERT_TRUE(best.has_value());
  const double d = best->result.delta.lower();
  // sqrt(ell) = sqrt(0.08) = 0.28: the certified delta is of that order (the paper's construction
  // gives 1e-2 to 1e-3 with the same ebar). Beyond 2 sqrt(ell) the table still works: near the
  // core the cells' inputs are close to deadbeat (u = -xhat / delta), as the closed form allows.
  EXPECT_GT(d, 0.1);
}

TEST(LocalConstruction, PlantedIncreaseRefutesEveryController) {
  // x' = u + b(x), b(x) = 2 max(0, 1 - 16 (x - 1/2)^2) >= 1 for |x - 1/2| <= 1/sqrt(32): there
  // every input gives x' >= 0, so L = x^2 does not decrease (L in the band).
  const auto p = test::MakePlantedViolation();
  const LocalResult r = CertifyLocal(*p, E1Options(0.05, 0.01));
  ASSERT_EQ(r.result.certificate.verdict, Verdict::kRefuted) << r.result.certificate.reason;
  ASSERT_TRUE(r.result.counterexample.has_value());
  const double x = r.result.counterexample->violation.x[0];
  EXPECT_GE(x, 0.5 - 1.0 / std::sqrt(32.0));
  EXPECT_LE(x, 0.5 + 1.0 / std::sqrt(32.0));
  EXPECT_TRUE(r.result.counterexample->in_band.value_or(false));
  EXPECT_GE(r.result.counterexample->violation.L.lower(), r.ell);
}

TEST(LocalConstruction, PlantedRestStateRefutesEveryController) {
  // f(x, u) = phi(x) u with phi = 0 on [0.45, 0.55]: f = 0 for every u there, L(x(delta)) = L(x).
  auto p = test::MakeScalarLinear(0.0, "planted-rest");
  const auto phi = [](const IVec& x) {
    return min(Interval(1.0), Interval(20.0) * max(Interval(0.0), abs(x[0] - Interval(0.5)) - Interval(0.05)));
  };
  p->f_ = [](const Vec& x, const Vec& u) -> Vec {
    const double ph = std::min(1.0, 20.0 * std::max(0.0, std::abs(x[0] - 0.5) - 0.05));
    return Vec::Constant(1, ph * u[0]);
  };
  p->fi_ = [phi](const IVec& x, const IVec& u) -> IVec { return IVec::Constant(1, phi(x) * u[0]); };
  p->jac_ = [](const IVec& x, const IVec& u) {
    // d phi / dx in [-20, 20] (0 away from the kinks), times u.
    IMat J(1, 1);
    J(0, 0) = Interval(-20.0, 20.0) * u[0];
    (void)x;
    return J;
  };
  p->G_ = nullptr;
  const LocalResult r = CertifyLocal(*p, E1Options(0.05, 0.01));
  ASSERT_EQ(r.result.certificate.verdict, Verdict::kRefuted) << r.result.certificate.reason;
  const double x = r.result.counterexample->violation.x[0];
  EXPECT_GE(x, 0.45);
  EXPECT_LE(x, 0.55);
}

TEST(LocalConstruction, DeterministicWithOneOrTwoThreads) {
  const auto p = test::MakeE4();
  LocalOptions o;
  o.S = Interval(0.8);
  o.s = Interval(0.4);
  o.delta = Interval(0.1);
  o.ebar = Interval(0.01);
  o.qbar = Interval(0.01);
  o.max_cells = 20000;
  o.parallel = false;
  const LocalResult a = CertifyLocal(*p, o);
  o.parallel = true;
  const LocalResult b = CertifyLocal(*p, o);
  EXPECT_EQ(a.result.certificate.verdict, b.result.certificate.verdict);
  EXPECT_EQ(a.table.ToJson(), b.table.ToJson());
  EXPECT_EQ(a.gamma, b.gamma);
  EXPECT_EQ(a.Delta_t, b.Delta_t);
  EXPECT_EQ(a.cells_checked, b.cells_checked);
}

TEST(LocalConstruction, RegisteredAndRunWritesTheTable) {
  const Construction* c = FindConstruction("local");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->id(), "local");
  const auto p = test::MakeScalarLinear(0.0, "e1");
  CertifyOptions o;
  o.S = Interval(0.8);
  o.s = Interval(0.4);
  o.ehat = Interval(0.05);
  o.qhat = Interval(0.0);
  o.delta = Interval(0.2);
  o.controller_out = ::testing::TempDir() + "/local_e1_table.json";
  const ConstructionResult r = c->Run(*p, o, Evidence{});
  ASSERT_EQ(r.certificate.verdict, Verdict::kCertified) << r.certificate.reason;
  EXPECT_EQ(r.construction, "local");
  EXPECT_NE(r.controller.find("certified input table"), std::string::npos);
  ASSERT_TRUE(r.region.c.has_value() && r.region.ell.has_value());
  EXPECT_LT(r.region.ell->upper(), r.region.c->lower());
  std::ifstream in(o.controller_out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("{\"format\": \"fbv-input-table\"", 0), 0u);
}

}  // namespace
}  // namespace fbv::bounds

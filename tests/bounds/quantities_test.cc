// Quantities of docs/theory.md 2.2 against the exact values of docs/theory.md section 8 (E1-E4; E5 and
// ENDI use the built-in models and are tested in tests/cli/check_quantities_test.cc).
#include "bounds/quantities.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cstdio>
#include <random>

#include "tests/bounds/test_problems.h"
#include "tests/test_utilities/quantity_expectations.h"

namespace fbv::bounds {
namespace {

// The rigorous end of q lies on the safe side of the exact value and within rel of it; a
// quantity defined directly on the inputs (both sides) must contain the exact value.
::testing::AssertionResult Tight(const Quantity& q, double exact, double rel = 1e-6) {
  if (!q.ok()) return ::testing::AssertionFailure() << q.name << " not finite (" << q.stop << ")";
  const double lo = q.enclosure.lower(), hi = q.enclosure.upper();
  const double r = q.rigorous();
  const bool safe = q.side == RigorousSide::kUpper ? r >= exact : r <= exact;
  if (!safe)
    return ::testing::AssertionFailure() << q.name << " = [" << lo << ", " << hi << "]: rigorous "
                                         << ToString(q.side) << " end on the wrong side of " << exact;
  if (std::abs(r - exact) > rel * std::abs(exact))
    return ::testing::AssertionFailure() << q.name << " = [" << lo << ", " << hi << "]: rigorous end "
                                         << r << " not within " << rel << " relative of " << exact;
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult Contains(const Quantity& q, double exact) {
  if (q.enclosure.lower() <= exact && exact <= q.enclosure.upper()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << q.name << " = [" << q.enclosure.lower() << ", "
                                       << q.enclosure.upper() << "] misses " << exact;
}

QuantityOptions SeedExampleOptions(double tol = 1e-8) { return test::SeedExampleBoxOptions(tol); }

struct Expected {
  double Lhat, Sstar, Lhatstar, LipL, Lipf, lhat, sstar, wbar, Mtilde;
};

// Every rigorous end within 1e-6 relative of docs/theory.md's exact value (Tight's default).
void CheckAll(const Problem& p, const Expected& e, double tol = 1e-8) {
  const Quantities q = ComputeQuantities(p, SeedExampleOptions(tol));
  for (const Quantity* x : q.All())
    std::printf("%-9s [%.17g, %.17g] %ld boxes %.3f s %s, stopped by %s\n", x->name.c_str(), x->enclosure.lower(),
                x->enclosure.upper(), x->boxes, x->seconds, x->stop.c_str(), ToString(x->stopped_by).c_str());
  EXPECT_TRUE(Tight(q.Lhat, e.Lhat));
  EXPECT_TRUE(Contains(q.Lhat, e.Lhat));
  EXPECT_TRUE(Contains(q.Mtilde, e.Mtilde) || q.Mtilde.enclosure.lower() > e.Mtilde);
  EXPECT_TRUE(Tight(q.Sstar, e.Sstar));
  EXPECT_TRUE(Tight(q.Lhatstar, e.Lhatstar));
  EXPECT_TRUE(Tight(q.LipL, e.LipL));
  if (e.Lipf == 0.0) {
    EXPECT_EQ(q.Lipf.enclosure.upper(), 0.0);
  } else {
    EXPECT_TRUE(Tight(q.Lipf, e.Lipf));
  }
  EXPECT_TRUE(Tight(q.shat, 0.3, 1e-15));
  EXPECT_TRUE(Tight(q.lhat, e.lhat));
  EXPECT_TRUE(Tight(q.sstar, e.sstar));
  EXPECT_TRUE(Tight(q.wbar, e.wbar));
  EXPECT_TRUE(Tight(q.Mtilde, e.Mtilde));
  EXPECT_FALSE(q.violation.has_value());
  EXPECT_TRUE(q.problems.empty()) << q.problems.front();
}

TEST(QuantitiesTest, E1MatchesTheorySection8) {
  CheckAll(*test::MakeScalarLinear(0.0, "e1"), {1, 1, 1, 2, 0, 0.09, 0.15, 0.15, 1});
}

TEST(QuantitiesTest, E2MatchesTheorySection8) {
  CheckAll(*test::MakeScalarLinear(0.5, "e2"), {1, 1, 1, 2, 0.5, 0.09, 0.15, 0.144375, 1.5});
}

TEST(QuantitiesTest, E3MatchesTheorySection8) {
  CheckAll(*test::MakeE3(), {1, 1, 1, 1, 0, 0.3, 0.075, 1, 1});
}

TEST(QuantitiesTest, E4MatchesTheorySection8) {
  CheckAll(*test::MakeE4(), {1, 1, 1, 2, 1, 0.09, 0.15, 0.15, 1 + std::sqrt(2.0)}, 1e-7);
}

TEST(QuantitiesTest, PlantedViolationIsFoundAndRechecked) {
  auto p = test::MakePlantedViolation();
  // Searches that cannot converge here (the sublevel set is the whole line): 20000 boxes each.
  const QuantityOptions o = test::SeedExampleBoxOptions(1e-4, 20000);
  const Quantities q = ComputeQuantities(*p, o);
  ASSERT_TRUE(q.violation.has_value());
  EXPECT_GT(q.violation->min_dini.lower(), 0.0);
  const double x = q.violation->x[0];
  EXPECT_GT(x, 0.375);
  EXPECT_LT(x, 0.625);
  EXPECT_LT(q.wbar.enclosure.upper(), 0.0);
}

TEST(QuantitiesTest, SpectralNormOfPointMatrices) {
  IMat R(2, 2);  // rotation by 0: identity scaled, and a general matrix
  R << Interval(3.0), Interval(0.0), Interval(4.0), Interval(5.0);
  // singular values of [[3,0],[4,5]]: sqrt of eigenvalues of [[25,20],[20,25]] = 45, 5
  const Interval s = SpectralNormBound(R);
  EXPECT_LE(s.lower(), std::sqrt(45.0));
  EXPECT_GE(s.upper(), std::sqrt(45.0));
  EXPECT_LT(Width(s), 1e-9);
  // Random interval matrices: every sampled member has its norm inside the bound.
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    IMat J(3, 4);
    Mat lo(3, 4), hi(3, 4);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) {
        const double a = u(gen), b = a + 0.1 * std::abs(u(gen));
        J(i, j) = Interval(a, b);
        lo(i, j) = a;
        hi(i, j) = b;
      }
    const Interval bound = SpectralNormBound(J);
    for (int k = 0; k < 20; ++k) {
      Mat A(3, 4);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) {
          const double t = 0.5 + 0.5 * u(gen) / 2.0;
          A(i, j) = lo(i, j) + t * (hi(i, j) - lo(i, j));
        }
      Eigen::JacobiSVD<Mat> svd(A);
      const double sigma = svd.singularValues()[0];
      EXPECT_LE(bound.lower(), sigma * (1 + 1e-12));
      EXPECT_GE(bound.upper(), sigma * (1 - 1e-12));
    }
  }
}

// docs/theory.md 2.3 (Clarke bound) and issue 17: an empty gradient enclosure of one piece that can
// be active means "not enclosed", never "no such piece". L(x) = min(G1, G2) on x' = u, U = [-1, 1],
// with G1 = 4 (gradient 0) and G2 = 1 - sqrt|x - 1/3|, whose gradient is unbounded at x = 1/3 and is
// reported empty on boxes that contain 1/3 (as the interval derivative 1 / (2 sqrt 0) of a problem
// file can be). G2 <= 1 < G1, so L = G2 and Lhat = sup_{|x| <= 1} L = L(1/3) = 1, at a point that is
// never a box centre. Dropping the empty piece leaves the gradient [0, 0] on those boxes, and the
// centred form of each is L(centre) < 1: Lhat's rigorous upper end fell below the true value.
class EmptyGradientPieceProblem : public test::CallbackProblem {
 public:
  EmptyGradientPieceProblem() {
    name_ = "empty-gradient-piece";
    U_ = {Interval(-1.0, 1.0)};
    f_ = [](const Vec&, const Vec& u) -> Vec { return u; };
    fi_ = [](const IVec&, const IVec& u) -> IVec { return u; };
    jac_ = [](const IVec&, const IVec&) { IMat J(1, 1); J(0, 0) = Interval(0.0); return J; };
    G_ = [](const Vec&) { return Mat::Ones(1, 1); };
    L_ = [](const Vec& x) { return std::min(4.0, 1.0 - std::sqrt(std::abs(x[0] - 1.0 / 3.0))); };
    grad_ = [](const Vec& x) -> Vec {
      const double d = x[0] - 1.0 / 3.0;
      return Vec::Constant(1, d > 0.0 ? -0.5 / std::sqrt(d) : 0.5 / std::sqrt(-d));
    };
    Li_ = [](const IVec& x) { return Interval(1.0) - sqrt(abs(x[0] - Third())); };
  }
  std::vector<IVec> EncloseGradients(const IVec& box) const override {
    const Interval d = box[0] - Third();
    IVec flat(1), steep(1);
    flat[0] = Interval(0.0);
    if (d.lower() > 0.0) steep[0] = -Interval(1.0) / (Interval(2.0) * sqrt(d));
    else if (d.upper() < 0.0) steep[0] = Interval(1.0) / (Interval(2.0) * sqrt(-d));
    else steep[0] = Interval::empty();
    return {flat, steep};
  }

 private:
  static Interval Third() { return Interval(1.0) / Interval(3.0); }
};

TEST(QuantitiesTest, EmptyGradientOfAPieceIsNotDropped) {
  const EmptyGradientPieceProblem p;
  QuantityOptions o = SeedExampleOptions(1e-6);
  o.budget_seconds = 4.0;
  const Quantities q = ComputeQuantities(p, o);
  ASSERT_TRUE(q.Lhat.ok()) << q.Lhat.stop;
  EXPECT_GE(q.Lhat.rigorous(), 1.0) << "Lhat = [" << q.Lhat.enclosure.lower() << ", "
                                    << q.Lhat.enclosure.upper() << "], sup L = 1 at x = 1/3";
  EXPECT_TRUE(Contains(q.Lhat, 1.0));
}

}  // namespace
}  // namespace fbv::bounds

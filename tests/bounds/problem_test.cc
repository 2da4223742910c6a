// The problem interface of bounds/problem.h: capabilities found by type (and withheld per instance
// through CapabilityOf::Provided), the convenience queries' neutral answers without them, and the
// default EnclosePieces / EncloseGradientNorm.
#include "bounds/problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bounds/numeric.h"
#include "tests/bounds/test_problems.h"

namespace fbv::bounds {
namespace {

using test::MakeE3;
using test::MakeE4;

bool Contains(const Interval& x, double v) { return x.lower() <= v && v <= x.upper(); }

TEST(ProblemTest, CapabilitiesWithheldPerInstanceAreNotFound) {
  const auto e4 = MakeE4();
  EXPECT_NE(FindCapability<ControlAffine>(*e4), nullptr);
  EXPECT_NE(FindCapability<ClfHessian>(*e4), nullptr);
  EXPECT_NE(FindCapability<JacobianFuEnclosure>(*e4), nullptr);
  // E3 derives from the same class but has no Hessian callback and no df/du callback.
  const auto e3 = MakeE3();
  EXPECT_EQ(FindCapability<ClfHessian>(*e3), nullptr);
  EXPECT_EQ(FindCapability<JacobianFuEnclosure>(*e3), nullptr);
  // Through Problem (the capability's own functions of the same name return the bare matrix).
  const Problem& p3 = *e3;
  EXPECT_FALSE(p3.EncloseHessian(PointBox(Vec::Zero(1))).has_value());
  EXPECT_FALSE(p3.JacobianFu(PointBox(Vec::Zero(1)), PointBox(Vec::Zero(1))).has_value());
  // Never derived: neutral answers, or an error for the ones with no neutral answer.
  EXPECT_EQ(FindCapability<ExactFlow>(*e4), nullptr);
  EXPECT_EQ(FindCapability<DecayRateFeedback>(*e4), nullptr);
  EXPECT_EQ(e4->DecayRateLowerBound(PointBox(Vec::Ones(2))), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(e4->FiniteStepRateLowerBound(PointBox(Vec::Ones(2)), Interval(0.1)),
            -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(e4->has_exact_flow());
  EXPECT_THROW(e4->ExactFlow(Vec::Ones(2), Vec::Ones(2), Vec(), 0.1), std::logic_error);
  auto nonaffine = MakeE4();
  nonaffine->G_ = nullptr;
  EXPECT_FALSE(nonaffine->control_affine());
  EXPECT_THROW(static_cast<const Problem&>(*nonaffine).InputMatrix(Vec::Ones(2)), std::logic_error);
}

TEST(ProblemTest, HessianWithNonFiniteEntriesIsNoHessian) {
  auto e4 = MakeE4();
  e4->hessi_ = [](const IVec&) { return IMat::Constant(2, 2, Interval::empty()); };
  EXPECT_NE(FindCapability<ClfHessian>(*e4), nullptr);
  EXPECT_FALSE(static_cast<const Problem&>(*e4).EncloseHessian(PointBox(Vec::Ones(2))).has_value());
}

TEST(ProblemTest, DefaultPiecesAndGradientNorm) {
  // L = |x|^2 on [0.5, 1] x [-1, -0.5]: one piece, value [0.5, 2], gradient 2 x, Hessian 2 I,
  // |grad L| = 2 |x| in [sqrt 2, 2 sqrt 2].
  const auto e4 = MakeE4();
  IVec box(2);
  box << Interval(0.5, 1.0), Interval(-1.0, -0.5);
  const auto pieces = e4->EnclosePieces(box);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].value.lower(), 0.5);
  EXPECT_EQ(pieces[0].value.upper(), 2.0);
  EXPECT_EQ(pieces[0].gradient[0].lower(), 1.0);
  EXPECT_EQ(pieces[0].gradient[1].upper(), -1.0);
  ASSERT_TRUE(pieces[0].hessian.has_value());
  EXPECT_EQ((*pieces[0].hessian)(0, 0).lower(), 2.0);
  const Interval g = e4->EncloseGradientNorm(box);
  EXPECT_TRUE(Contains(g, std::sqrt(2.0)));
  EXPECT_TRUE(Contains(g, 2 * std::sqrt(2.0)));
  EXPECT_LE(g.upper() - g.lower(), std::sqrt(2.0) * (1 + 1e-15));
  // E3 (L = |x|): no Hessian in its piece.
  const auto e3 = MakeE3();
  IVec b1(1);
  b1 << Interval(-0.5, 0.25);
  const auto p3 = e3->EnclosePieces(b1);
  ASSERT_EQ(p3.size(), 1u);
  EXPECT_FALSE(p3[0].hessian.has_value());
  EXPECT_TRUE(Contains(p3[0].value, 0.0) && Contains(p3[0].value, 0.5));
}

TEST(ProblemTest, NumericHelpers) {
  const Vec x = Vec{{3.0, 4.0}};
  EXPECT_EQ(Norm(x).lower(), 5.0);
  EXPECT_EQ(Norm(x).upper(), 5.0);
  IVec a(2), b(2);
  a << Interval(-1.0, 1.0), Interval(2.0);
  b << Interval(1.0, 2.0), Interval(-1.0);
  EXPECT_EQ(Dot(a, b).lower(), -4.0);
  EXPECT_EQ(Dot(a, b).upper(), 0.0);
  EXPECT_EQ(SquaredNorm(a).lower(), 4.0);  // Square([-1, 1]) = [0, 1], not [-1, 1]
  EXPECT_EQ(SquaredNorm(a).upper(), 5.0);
  EXPECT_TRUE(Contains(Norm(Vec{{0.1, 0.2}}), std::hypot(0.1, 0.2)));
}

}  // namespace
}  // namespace fbv::bounds

// Capabilities of the problem interface (bounds/problem.h), found by type: which built-in models
// and problem files have which, the pieces of EnclosePieces, and the interval ENDI exact flow
// (clf/endi.h ExactFlow over Interval, docs/theory.md 6.4) against its double flow.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "bounds/numeric.h"
#include "bounds/problem.h"
#include "clf/endi_problem.h"
#include "clf/problem_file.h"
#include "clf/registry.h"

namespace fbv::clf {
namespace {

using bounds::FindCapability;
using bounds::Interval;
using bounds::IVec;
using bounds::Vec;

/// A problem file called `endi` with ENDI's dimensions and input box but other dynamics and CLF.
const std::string kNamedEndi = std::string(FBV_SOURCE_DIR) + "/tests/data/named_endi.yaml";

const char* kPendulum = R"(name: pendulum
state: [x1, x2]
input: [u]
input_box: [[-1, 1]]
dynamics:
  - x2
  - -0.5*sin(x1) + u
clf:
  expression: x1^2 + x1*x2 + x2^2
defaults: {S: 1.0, s: 0.4, delta: 0.1}
)";

bool Contains(const Interval& x, double v) { return x.lower() <= v && v <= x.upper(); }

TEST(CapabilitiesTest, BuiltinEndiHasExactFlowControlAffineAndEndiModel) {
  const auto p = MakeProblem("endi");
  EXPECT_NE(FindCapability<bounds::ExactFlow>(*p), nullptr);
  EXPECT_NE(FindCapability<bounds::ControlAffine>(*p), nullptr);
  EXPECT_NE(FindCapability<EndiModel>(*p), nullptr);
  EXPECT_NE(FindCapability<EndiProblem>(*p), nullptr);
  EXPECT_TRUE(p->has_exact_flow());
  // ENDI's Hessian, feedback bounds and gradient-norm closed form are not provided.
  EXPECT_EQ(FindCapability<bounds::ClfHessian>(*p), nullptr);
  EXPECT_EQ(FindCapability<bounds::DecayRateFeedback>(*p), nullptr);
  EXPECT_EQ(p->DecayRateLowerBound(bounds::PointBox(Vec::Ones(5))), -std::numeric_limits<double>::infinity());
}

TEST(CapabilitiesTest, ProblemFileHasNoExactFlowEvenWhenNamedEndi) {
  for (const auto& p : {MakeProblem(kNamedEndi), LoadProblemText(kPendulum, "p.yaml")}) {
    EXPECT_EQ(FindCapability<bounds::ExactFlow>(*p), nullptr) << p->name();
    EXPECT_EQ(FindCapability<EndiModel>(*p), nullptr) << p->name();
    EXPECT_EQ(FindCapability<EndiProblem>(*p), nullptr) << p->name();
    EXPECT_FALSE(p->has_exact_flow());
    EXPECT_THROW(p->ExactFlow(Vec::Zero(p->n()), Vec::Zero(p->m()), Vec(), 0.1), std::logic_error);
  }
  EXPECT_EQ(MakeProblem(kNamedEndi)->name(), "endi");
}

TEST(CapabilitiesTest, ControlAffineProvidedOnlyWhenFIsAffineInU) {
  const auto affine = LoadProblemText(kPendulum, "p.yaml");
  ASSERT_NE(FindCapability<bounds::ControlAffine>(*affine), nullptr);
  EXPECT_EQ(FindCapability<bounds::ControlAffine>(*affine)->InputMatrix(Vec::Zero(2)), affine->InputMatrix(Vec::Zero(2)));
  std::string text = kPendulum;
  text.replace(text.find("+ u"), 3, "+ u^3");
  const auto nonaffine = LoadProblemText(text, "p.yaml");
  EXPECT_EQ(FindCapability<bounds::ControlAffine>(*nonaffine), nullptr);
  EXPECT_FALSE(nonaffine->control_affine());
}

TEST(CapabilitiesTest, NiHasItsFeedbackBoundsAndGradientNormClosedForm) {
  const auto ni = MakeProblem("ni");
  EXPECT_NE(FindCapability<bounds::DecayRateFeedback>(*ni), nullptr);
  EXPECT_NE(FindCapability<bounds::FiniteStepRateBound>(*ni), nullptr);
  EXPECT_NE(FindCapability<bounds::GradientNormEnclosure>(*ni), nullptr);
  EXPECT_EQ(FindCapability<bounds::ExactFlow>(*ni), nullptr);
  // Through the convenience query the same bound as through the capability.
  IVec X(3);
  X << Interval(0.3, 0.4), Interval(-0.2, -0.1), Interval(0.5, 0.6);
  EXPECT_EQ(ni->DecayRateLowerBound(X), FindCapability<bounds::DecayRateFeedback>(*ni)->DecayRateLowerBound(X));
}

TEST(CapabilitiesTest, HessianCapabilityOnlyForSmoothClosedFormClfs) {
  EXPECT_NE(FindCapability<bounds::ClfHessian>(*MakeProblem("e4")), nullptr);
  EXPECT_EQ(FindCapability<bounds::ClfHessian>(*MakeProblem("e3")), nullptr);
  EXPECT_EQ(FindCapability<bounds::ClfHessian>(*MakeProblem("e5")), nullptr);
}

TEST(CapabilitiesTest, EnclosePiecesCarriesValueGradientAndHessian) {
  // e4: L = |x|^2, one piece; value = EncloseL, gradient = EncloseGradients, Hessian = 2 I.
  const auto e4 = MakeProblem("e4");
  IVec box(e4->n());
  for (int i = 0; i < box.size(); ++i) box[i] = Interval(0.1 * i - 0.2, 0.1 * i + 0.3);
  const auto pieces = e4->EnclosePieces(box);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].value.lower(), e4->EncloseL(box).lower());
  EXPECT_EQ(pieces[0].value.upper(), e4->EncloseL(box).upper());
  const auto grads = e4->EncloseGradients(box);
  ASSERT_EQ(grads.size(), 1u);
  for (int i = 0; i < box.size(); ++i) {
    EXPECT_EQ(pieces[0].gradient[i].lower(), grads[0][i].lower());
    EXPECT_EQ(pieces[0].gradient[i].upper(), grads[0][i].upper());
  }
  ASSERT_TRUE(pieces[0].hessian.has_value());
  for (int i = 0; i < box.size(); ++i)
    for (int j = 0; j < box.size(); ++j) EXPECT_TRUE(Contains((*pieces[0].hessian)(i, j), i == j ? 2.0 : 0.0));
  // ENDI: one piece per run of lambda cells, each with L's enclosure as its value.
  const auto endi = MakeProblem("endi");
  IVec xb(5);
  xb << Interval(-1.0, -0.95), Interval(0.45, 0.5), Interval(0.15, 0.2), Interval(0.05, 0.1), Interval(0.1, 0.15);
  const auto ep = endi->EnclosePieces(xb);
  const auto eg = endi->EncloseGradients(xb);
  ASSERT_EQ(ep.size(), eg.size());
  ASSERT_FALSE(ep.empty());
  const Vec x = (Vec(5) << -0.97, 0.47, 0.17, 0.07, 0.12).finished();
  const double Lx = endi->L(x);
  for (const auto& piece : ep) {
    EXPECT_TRUE(Contains(piece.value, Lx));
    EXPECT_FALSE(piece.hessian.has_value());
  }
  // A problem with no enclosure over the box has no pieces.
  IVec bad = xb;
  bad[0] = Interval::empty();
  EXPECT_TRUE(endi->EnclosePieces(bad).empty());
}

/// The interval flow from boxes around random points contains the double flow at points sampled
/// in the boxes (corners included), for random radii from 1e-9 to 0.3 and t in [0, 1].
TEST(CapabilitiesTest, IntervalEndiFlowContainsDoubleFlowAtSampledPoints) {
  const auto p = MakeProblem("endi");
  const auto* flow = FindCapability<bounds::ExactFlow>(*p);
  ASSERT_NE(flow, nullptr);
  std::mt19937_64 rng(171);
  std::uniform_real_distribution<double> X(-2.0, 2.0), U(-1.0, 1.0), Q(-0.2, 0.2), T(0.0, 1.0), unit(0.0, 1.0);
  std::uniform_real_distribution<double> logr(-9.0, std::log10(0.3));
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const bool with_q = k % 3 != 0;
    Vec xc(5), uc(2), qc(with_q ? 5 : 0);
    for (int i = 0; i < 5; ++i) xc[i] = X(rng);
    for (int i = 0; i < 2; ++i) uc[i] = U(rng);
    for (int i = 0; i < qc.size(); ++i) qc[i] = Q(rng);
    const double tc = T(rng);
    const double r = std::pow(10.0, logr(rng));
    const auto around = [&](const Vec& c) {
      IVec b(c.size());
      for (int i = 0; i < c.size(); ++i) b[i] = Interval(c[i] - r * unit(rng), c[i] + r * unit(rng));
      return b;
    };
    const IVec xb = around(xc), ub = around(uc), qb = around(qc);
    const Interval tb(std::max(0.0, tc - r * unit(rng)), tc + r * unit(rng));
    const IVec enc = flow->EncloseFlow(xb, ub, qb, tb);
    ASSERT_EQ(enc.size(), 5);
    for (int s = 0; s < 40; ++s) {
      // Samples: the lower and upper corners, then uniform points of the boxes.
      const auto pick = [&](const Interval& iv) {
        if (s == 0) return iv.lower();
        if (s == 1) return iv.upper();
        return std::clamp(iv.lower() + unit(rng) * (iv.upper() - iv.lower()), iv.lower(), iv.upper());
      };
      Vec x(5), u(2), q(qb.size());
      for (int i = 0; i < 5; ++i) x[i] = pick(xb[i]);
      for (int i = 0; i < 2; ++i) u[i] = pick(ub[i]);
      for (int i = 0; i < q.size(); ++i) q[i] = pick(qb[i]);
      const double t = pick(tb);
      const Vec y = flow->Flow(x, u, q, t);
      for (int i = 0; i < 5; ++i) {
        EXPECT_TRUE(Contains(enc[i], y[i])) << "k = " << k << " s = " << s << " i = " << i << ": " << y[i]
                                            << " not in [" << enc[i].lower() << ", " << enc[i].upper() << "]";
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 300 * 40 * 5);
}

/// At point boxes the interval flow contains the double flow and is a few ulps wide (relative to
/// the size of the terms, |x|^3-like for phi3).
TEST(CapabilitiesTest, IntervalEndiFlowAtPointBoxesAgreesWithDoubleFlow) {
  const auto p = MakeProblem("endi");
  const auto* flow = FindCapability<bounds::ExactFlow>(*p);
  ASSERT_NE(flow, nullptr);
  std::mt19937_64 rng(172);
  std::uniform_real_distribution<double> X(-2.0, 2.0), U(-1.0, 1.0), Q(-0.2, 0.2), T(0.0, 1.0);
  const double eps = std::numeric_limits<double>::epsilon();
  for (int k = 0; k < 2000; ++k) {
    Vec x(5), u(2), q(5);
    for (int i = 0; i < 5; ++i) x[i] = X(rng), q[i] = k % 2 ? Q(rng) : 0.0;
    for (int i = 0; i < 2; ++i) u[i] = U(rng);
    const double t = T(rng);
    const Vec y = flow->Flow(x, u, q, t);
    const IVec enc = flow->EncloseFlow(bounds::PointBox(x), bounds::PointBox(u), bounds::PointBox(q), Interval(t));
    const double scale = std::pow(1.0 + x.lpNorm<Eigen::Infinity>() + 1.0 + 0.2, 3) * std::pow(1.0 + t, 3);
    for (int i = 0; i < 5; ++i) {
      EXPECT_TRUE(Contains(enc[i], y[i])) << "k = " << k << " i = " << i;
      EXPECT_LE(enc[i].upper() - enc[i].lower(), 16 * eps * scale) << "k = " << k << " i = " << i;
    }
    // With q of size 0 (no disturbance) the flow is the one with q = 0.
    if (k % 2 == 0) {
      const IVec enc0 = flow->EncloseFlow(bounds::PointBox(x), bounds::PointBox(u), IVec(), Interval(t));
      for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(enc0[i].lower(), enc[i].lower());
        EXPECT_EQ(enc0[i].upper(), enc[i].upper());
      }
    }
  }
}

}  // namespace
}  // namespace fbv::clf

// bounds/decay.h on a small self-contained problem: L(x) = min(|x - a|^2, |x + a|^2) - |a|^2 ... a
// min-type CLF with two pieces, so that ties give two active gradients (Danskin).
#include "bounds/decay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace fbv::bounds {
namespace {

/// x' = A x + B(u) in R^2, U = [-1, 1] x [-2, 1] (asymmetric, to test the vertex choice).
/// affine: B(u) = (u1, u2 + u1/2); nonaffine: B(u) = (u1^2 - 0.5, u2).
/// L(x) = min(|x - a|^2, |x + a|^2) with a = (1, 0) (two pieces; a tie on x1 = 0).
class TwoPieceProblem : public Problem, public ControlAffine {
 public:
  explicit TwoPieceProblem(bool affine) : affine_(affine) {}
  std::string name() const override { return affine_ ? "two-piece" : "two-piece-nonaffine"; }
  std::string description() const override { return "test problem"; }
  int n() const override { return 2; }
  int m() const override { return 2; }
  const std::vector<Interval>& input_box() const override { return ubox_; }
  bool Provided(const ControlAffine*) const override { return affine_; }
  ProblemDefaults defaults() const override { return {}; }
  Vec F(const Vec& x, const Vec& u) const override {
    Vec f(2);
    if (affine_) f << x[1] + u[0], -x[0] + u[1] + 0.5 * u[0];
    else f << x[1] + u[0] * u[0] - 0.5, -x[0] + u[1];
    return f;
  }
  IVec F(const IVec& x, const IVec& u) const override {
    IVec f(2);
    if (affine_) f << x[1] + u[0], -x[0] + u[1] + Interval(0.5) * u[0];
    else f << x[1] + Square(u[0]) - Interval(0.5), -x[0] + u[1];
    return f;
  }
  IMat JacobianFx(const IVec&, const IVec&) const override {
    IMat J(2, 2);
    J << Interval(0.0), Interval(1.0), Interval(-1.0), Interval(0.0);
    return J;
  }
  Mat InputMatrix(const Vec&) const override {
    Mat B(2, 2);
    B << 1.0, 0.0, 0.5, 1.0;
    return B;
  }
  ClfPoint EvalL(const Vec& x) const override {
    const double l1 = Square(x[0] - 1) + Square(x[1]), l2 = Square(x[0] + 1) + Square(x[1]);
    ClfPoint p;
    p.value = std::min(l1, l2);
    Vec g1(2), g2(2);
    g1 << 2 * (x[0] - 1), 2 * x[1];
    g2 << 2 * (x[0] + 1), 2 * x[1];
    if (l1 <= l2) p.active_gradients.push_back(g1);
    if (l2 <= l1) p.active_gradients.push_back(g2);
    return p;
  }
  Interval EncloseL(const IVec& b) const override {
    const Interval l1 = Square(b[0] - Interval(1.0)) + Square(b[1]), l2 = Square(b[0] + Interval(1.0)) + Square(b[1]);
    return Interval(std::min(l1.lower(), l2.lower()), std::min(l1.upper(), l2.upper()));
  }
  std::vector<IVec> EncloseGradients(const IVec& b) const override {
    const Interval l1 = Square(b[0] - Interval(1.0)) + Square(b[1]), l2 = Square(b[0] + Interval(1.0)) + Square(b[1]);
    std::vector<IVec> out;
    IVec g1(2), g2(2);
    g1 << Interval(2.0) * (b[0] - Interval(1.0)), Interval(2.0) * b[1];
    g2 << Interval(2.0) * (b[0] + Interval(1.0)), Interval(2.0) * b[1];
    if (!(l1.lower() > l2.upper())) out.push_back(g1);
    if (!(l2.lower() > l1.upper())) out.push_back(g2);
    return out;
  }

 private:
  bool affine_;
  std::vector<Interval> ubox_{Interval(-1.0, 1.0), Interval(-2.0, 1.0)};
};

/// min over a fine u-grid of min over the active gradients of <g, f(x, u)>.
double BruteForceDini(const Problem& p, const Vec& x, int per = 81) {
  const ClfPoint c = p.EvalL(x);
  double best = INFINITY;
  const auto& U = p.input_box();
  for (int a = 0; a < per; ++a)
    for (int b = 0; b < per; ++b) {
      Vec u(2);
      u << U[0].lower() + (U[0].upper() - U[0].lower()) * a / (per - 1),
          U[1].lower() + (U[1].upper() - U[1].lower()) * b / (per - 1);
      best = std::min(best, LowerDini(c, p.F(x, u)));
    }
  return best;
}

TEST(DecayTest, ControlAffineBoxMinimumIsExactAndAttainedAtAVertex) {
  const TwoPieceProblem p(true);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int k = 0; k < 1000; ++k) {
    Vec x(2);
    x << U(rng), U(rng);
    const DecayPoint d = DecayAt(p, x);
    EXPECT_TRUE(d.exact);
    EXPECT_NEAR(d.dini, BruteForceDini(p, x), 1e-12);  // vertices are on the grid
    EXPECT_NEAR(d.w, -d.dini, 0.0);
    EXPECT_NEAR(LowerDini(d.clf, p.F(x, d.u)), d.dini, 1e-12);  // u attains it
    EXPECT_TRUE(d.u[0] == -1.0 || d.u[0] == 1.0 || d.u[0] == 0.0);
    EXPECT_TRUE(d.u[1] == -2.0 || d.u[1] == 1.0 || d.u[1] == -0.5);
  }
}

TEST(DecayTest, TiesUseTheMinimumOverActiveGradients) {
  const TwoPieceProblem p(true);
  Vec x(2);
  x << 0.0, 0.3;  // tie: both pieces active, gradients (-2, 0.6) and (2, 0.6)
  const DecayPoint d = DecayAt(p, x);
  ASSERT_EQ(d.clf.active_gradients.size(), 2u);
  // f = (0.3 + u1, u2 + u1/2): min over pieces and vertices, by hand:
  // piece 1: -2(0.3 + u1) + 0.6(u2 + u1/2) = -0.6 - 1.7 u1 + 0.6 u2 -> u = (1, -2): -3.5
  // piece 2:  2(0.3 + u1) + 0.6(u2 + u1/2) =  0.6 + 2.3 u1 + 0.6 u2 -> u = (-1, -2): -2.9
  EXPECT_NEAR(d.dini, -3.5, 1e-15);
  EXPECT_NEAR(d.w, 3.5, 1e-15);
  EXPECT_EQ(d.active_index, 0);
  EXPECT_EQ(d.u[0], 1.0);
  EXPECT_EQ(d.u[1], -2.0);
}

TEST(DecayTest, NonAffineFallbackIsACandidateThatNeverOverstatesTheDecay) {
  const TwoPieceProblem p(false);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int k = 0; k < 300; ++k) {
    Vec x(2);
    x << U(rng), U(rng);
    const DecayPoint d = DecayAt(p, x);
    EXPECT_FALSE(d.exact);
    EXPECT_GE(d.dini, BruteForceDini(p, x) - 1e-12);  // a minimum over a subset
    EXPECT_NEAR(LowerDini(d.clf, p.F(x, d.u)), d.dini, 1e-12);
  }
}

TEST(DecayTest, EncloseDiniWithInputContainsThePointDini) {
  const TwoPieceProblem p(true);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-2.0, 2.0), u01(0.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    IVec box(2);
    const double c0 = U(rng), c1 = U(rng), w = 1e-3 * u01(rng);
    box << Interval(c0 - w, c0 + w), Interval(c1 - w, c1 + w);
    Vec u(2);
    u << -1.0, 0.25;
    const Interval D = EncloseDiniWithInput(p, box, u);
    Vec x(2);
    x << c0 + w * (2 * u01(rng) - 1), c1 + w * (2 * u01(rng) - 1);
    const double d = LowerDini(p.EvalL(x), p.F(x, u));
    EXPECT_LE(D.lower(), d);
    EXPECT_GE(D.upper(), d);
  }
}

TEST(DecayTest, BadInputs) {
  const TwoPieceProblem p(true);
  EXPECT_THROW(DecayAt(p, Vec::Zero(3)), std::invalid_argument);
  EXPECT_TRUE(std::isnan(LowerDini(ClfPoint{}, Vec::Zero(2))));
}

}  // namespace
}  // namespace fbv::bounds

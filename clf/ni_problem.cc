#include "clf/ni_problem.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace fbv::clf {

using bounds::Interval;
using bounds::IVec;
using bounds::Vec;

namespace {
constexpr double kPi = std::numbers::pi;

std::string NiDescription() {
  return "NI (nonholonomic integrator, docs/theory.md 6.1): x = (phi1, phi2, phi3), u = (omega1, omega2) in "
         "U = [-1,1]^2; phi1' = omega1, phi2' = omega2, phi3' = phi1 omega2 - phi2 omega1. CLF (closed "
         "form, docs/theory.md 6.2): LTilde(phi) = (rho - |phi3|)^2 + phi3^2, rho = sqrt(phi1^2 + phi2^2) "
         "= min over lambda of phi1^2 + phi2^2 + 2 phi3^2 - 2 phi3 (phi1 cos lambda + phi2 sin lambda).";
}

/// Gradient of FTilde at lambda (docs/theory.md 6.2).
Vec GradFTildeAt(const Vec& x, double l) {
  Vec g(3);
  const double c = std::cos(l), s = std::sin(l);
  g << 2.0 * (x[0] - x[2] * c), 2.0 * (x[1] - x[2] * s), 4.0 * x[2] - 2.0 * (x[0] * c + x[1] * s);
  return g;
}

std::vector<Interval> UnitBox() { return {Interval(-1.0, 1.0), Interval(-1.0, 1.0)}; }
}  // namespace

NiProblem::NiProblem(std::string name, bounds::ProblemDefaults defaults)
    : ClosedFormProblem<NiModel>(std::move(name), NiDescription(), UnitBox(), true, defaults) {}

bounds::ClfPoint NiProblem::EvalL(const Vec& x) const {
  bounds::ClfPoint p;
  p.value = L(x);
  const double rho = std::hypot(x[0], x[1]);
  const auto add = [&](double l) {
    l = std::fmod(l + 4.0 * kPi, 2.0 * kPi);
    p.lambda_minimizers.push_back(l);
    p.active_gradients.push_back(GradFTildeAt(x, l));
  };
  if (rho > 0.0) {
    const double base = std::atan2(x[1], x[0]);
    if (x[2] > 0.0) {
      add(base);
    } else if (x[2] < 0.0) {
      add(base + kPi);
    } else {
      add(base);
      add(base + kPi);
    }
  } else if (x[2] != 0.0) {
    for (int k = 0; k < 16; ++k) add(k * kPi / 8.0);
  } else {
    add(0.0);
  }
  return p;
}

IVec NiProblem::GradientOver(const IVec& box) const {
  using bounds::FastInterval;
  bounds::UpwardScope upward;
  const FastInterval unit(-1.0, 1.0);
  const FastInterval x0 = bounds::ToFast(box[0]), x1 = bounds::ToFast(box[1]), x2 = bounds::ToFast(box[2]);
  const FastInterval rho = sqrt(bounds::Square(x0) + bounds::Square(x1));
  FastInterval u1 = unit, u2 = unit;
  if (rho.lower() > 0.0) {
    u1 = boost::numeric::intersect(x0 / rho, unit);
    u2 = boost::numeric::intersect(x1 / rho, unit);
  }
  const FastInterval sigma =
      x2.lower() > 0.0 ? FastInterval(1.0) : (x2.upper() < 0.0 ? FastInterval(-1.0) : unit);
  const FastInterval a3 = abs(x2);
  IVec g(3);
  g[0] = bounds::ToInterval(FastInterval(2.0) * x0 - FastInterval(2.0) * a3 * u1);
  g[1] = bounds::ToInterval(FastInterval(2.0) * x1 - FastInterval(2.0) * a3 * u2);
  g[2] = bounds::ToInterval(FastInterval(4.0) * x2 - FastInterval(2.0) * rho * sigma);
  return g;
}

// At smooth points |grad LTilde|^2 = 4 (rho - |phi3|)^2 + (4 |phi3| - 2 rho)^2 (= 4 (2 rho^2 -
// 6 rho |phi3| + 5 phi3^2), docs/theory.md 6.2). The expression is continuous, so it is also the squared
// norm of every limiting gradient at the kinks (phi3 = 0 or rho = 0), and the Clarke gradient, their
// convex hull, has no element of larger norm. Each square is enclosed tightly, so boxes at the
// maximiser rho = 0, |phi3| = R get a second-order bound.
Interval NiProblem::EncloseGradientNorm(const IVec& box) const {
  using F = bounds::FastInterval;
  bounds::UpwardScope upward;
  const F rho = sqrt(bounds::Square(bounds::ToFast(box[0])) + bounds::Square(bounds::ToFast(box[1])));
  const F a3 = abs(bounds::ToFast(box[2]));
  const F q = F(4.0) * bounds::Square(rho - a3) + bounds::Square(F(4.0) * a3 - F(2.0) * rho);
  return bounds::ToInterval(sqrt(q));
}

double NiProblem::DecayRateLowerBound(const IVec& box) const {
  using F = bounds::FastInterval;
  bounds::UpwardScope upward;
  const F rho = sqrt(bounds::Square(bounds::ToFast(box[0])) + bounds::Square(bounds::ToFast(box[1])));
  const F a3 = abs(bounds::ToFast(box[2]));
  const F w = F(2.0) * sqrt(bounds::Square(rho - a3) + bounds::Square(rho * (F(2.0) * a3 - rho)));
  return bounds::IsEmpty(w) ? -std::numeric_limits<double>::infinity() : w.lower();
}

// At the kinks the same holds for a suitable minimiser: at phi3 = 0 take lambda = atan2(phi2, phi1),
// whose c has |c| = 2 rho sqrt(1 + rho^2) = w_NI; on the phi3 axis any lambda, |c| = 2 |phi3| = w_NI.
double NiProblem::FiniteStepRateLowerBound(const IVec& box, const Interval& delta) const {
  const double w = DecayRateLowerBound(box);
  if (!(w > -std::numeric_limits<double>::infinity()) || !(delta.lower() >= 0.0))
    return -std::numeric_limits<double>::infinity();
  using F = bounds::FastInterval;
  bounds::UpwardScope upward;
  const F rho2 = bounds::Square(bounds::ToFast(box[0])) + bounds::Square(bounds::ToFast(box[1]));
  const F loss = F(0.5) * bounds::ToFast(delta) * (F(3.0) + sqrt(F(5.0))) * (F(1.0) + rho2);
  const F r = F(w) - loss;
  return bounds::IsEmpty(r) ? -std::numeric_limits<double>::infinity() : r.lower();
}

namespace {
bounds::ProblemDefaults NiDefaults(double S, double delta) {
  bounds::ProblemDefaults d;
  d.S = S;
  d.s = 0.4;
  d.delta = delta;
  d.r = 0.1;
  d.alpha = 0.1;
  return d;
}
}  // namespace

std::unique_ptr<bounds::Problem> MakeNiProblem() {
  return std::make_unique<NiProblem>("ni", NiDefaults(1.1445523142259597, 0.25));
}

/// E5 of docs/theory.md section 8: the NI with the section's defaults (S = 1, delta = 0.1).
std::unique_ptr<bounds::Problem> MakeE5Problem() { return std::make_unique<NiProblem>("e5", NiDefaults(1.0, 0.1)); }

}  // namespace fbv::clf

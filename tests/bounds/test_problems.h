#pragma once
// Small problems written independently of clf/ for the bounds/ tests: E1-E4 of docs/theory.md section 8
// and a planted decay violation. Each is f(x, u) with its Jacobian and a smooth or |x| CLF.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "bounds/problem.h"

namespace fbv::bounds::test {

/// A problem assembled from callbacks (interval and double forms written side by side).
class CallbackProblem : public Problem, public ControlAffine, public ClfHessian, public JacobianFuEnclosure {
 public:
  std::string name_ = "test";
  int n_ = 1, m_ = 1;
  std::vector<Interval> U_;
  ProblemDefaults defaults_;
  std::function<Vec(const Vec&, const Vec&)> f_;
  std::function<IVec(const IVec&, const IVec&)> fi_;
  std::function<IMat(const IVec&, const IVec&)> jac_;
  std::function<Mat(const Vec&)> G_;  // input matrix (control-affine)
  std::function<double(const Vec&)> L_;
  std::function<Vec(const Vec&)> grad_;
  std::function<Interval(const IVec&)> Li_;
  std::function<IVec(const IVec&)> gradi_;
  std::function<IMat(const IVec&)> hessi_;                 // optional: Hessian of a smooth L
  std::function<IMat(const IVec&, const IVec&)> jacu_;     // optional: df/du

  std::string name() const override { return name_; }
  std::string description() const override { return "test problem " + name_; }
  int n() const override { return n_; }
  int m() const override { return m_; }
  const std::vector<Interval>& input_box() const override { return U_; }
  bool Provided(const ControlAffine*) const override { return static_cast<bool>(G_); }
  bool Provided(const ClfHessian*) const override { return static_cast<bool>(hessi_); }
  bool Provided(const JacobianFuEnclosure*) const override { return static_cast<bool>(jacu_); }
  ProblemDefaults defaults() const override { return defaults_; }
  Vec F(const Vec& x, const Vec& u) const override { return f_(x, u); }
  IVec F(const IVec& x, const IVec& u) const override { return fi_(x, u); }
  IMat JacobianFx(const IVec& x, const IVec& u) const override { return jac_(x, u); }
  Mat InputMatrix(const Vec& x) const override { return G_(x); }
  ClfPoint EvalL(const Vec& x) const override {
    ClfPoint p;
    p.value = L_(x);
    p.active_gradients.push_back(grad_(x));
    return p;
  }
  Interval EncloseL(const IVec& box) const override { return Li_(box); }
  std::vector<IVec> EncloseGradients(const IVec& box) const override { return {gradi_(box)}; }
  IMat EncloseHessian(const IVec& box) const override { return hessi_(box); }
  IMat JacobianFu(const IVec& x, const IVec& u) const override { return jacu_(x, u); }
};

inline Interval SumSq(const IVec& x) {
  Interval q(0.0);
  for (int i = 0; i < x.size(); ++i) q += Square(x[i]);
  return q;
}

/// L = |x|^2 in R^n.
inline void SetSquaredNormClf(CallbackProblem& p) {
  p.L_ = [](const Vec& x) { return x.squaredNorm(); };
  p.grad_ = [](const Vec& x) -> Vec { return 2.0 * x; };
  p.Li_ = [](const IVec& x) { return SumSq(x); };
  p.gradi_ = [](const IVec& x) -> IVec { return Interval(2.0) * x; };
  p.hessi_ = [](const IVec& x) -> IMat {
    const int n = static_cast<int>(x.size());
    IMat H = IMat::Constant(n, n, Interval(0.0));
    for (int i = 0; i < n; ++i) H(i, i) = Interval(2.0);
    return H;
  };
}

/// E1 (a = 0) or E2 (a = 1/2): x' = a x + u, U = [-1, 1], L = x^2.
inline std::unique_ptr<CallbackProblem> MakeScalarLinear(double a, const std::string& name) {
  auto p = std::make_unique<CallbackProblem>();
  p->name_ = name;
  p->U_ = {Interval(-1.0, 1.0)};
  p->f_ = [a](const Vec& x, const Vec& u) -> Vec { return a * x + u; };
  p->fi_ = [a](const IVec& x, const IVec& u) -> IVec { return Interval(a) * x + u; };
  p->jac_ = [a](const IVec&, const IVec&) { IMat J(1, 1); J(0, 0) = Interval(a); return J; };
  p->G_ = [](const Vec&) { return Mat::Ones(1, 1); };
  SetSquaredNormClf(*p);
  return p;
}

/// E3: x' = u, U = [-1, 1], L = |x| (Clarke gradient [-1, 1] at 0).
inline std::unique_ptr<CallbackProblem> MakeE3() {
  auto p = MakeScalarLinear(0.0, "e3");
  p->hessi_ = nullptr;  // L = |x| is not twice differentiable at 0
  p->L_ = [](const Vec& x) { return std::abs(x[0]); };
  p->grad_ = [](const Vec& x) -> Vec { return Vec::Constant(1, x[0] >= 0 ? 1.0 : -1.0); };
  p->Li_ = [](const IVec& x) { return abs(x[0]); };
  p->gradi_ = [](const IVec& x) -> IVec {
    IVec g(1);
    if (x[0].lower() > 0) g[0] = Interval(1.0);
    else if (x[0].upper() < 0) g[0] = Interval(-1.0);
    else g[0] = Interval(-1.0, 1.0);
    return g;
  };
  return p;
}

/// E4: x' = A x + u, A = [[0, 1], [-1, 0]], U = [-1, 1]^2, L = |x|^2.
inline std::unique_ptr<CallbackProblem> MakeE4() {
  auto p = std::make_unique<CallbackProblem>();
  p->name_ = "e4";
  p->n_ = 2;
  p->m_ = 2;
  p->U_ = {Interval(-1.0, 1.0), Interval(-1.0, 1.0)};
  p->f_ = [](const Vec& x, const Vec& u) -> Vec { return Vec{{x[1] + u[0], -x[0] + u[1]}}; };
  p->fi_ = [](const IVec& x, const IVec& u) -> IVec {
    IVec f(2);
    f << x[1] + u[0], -x[0] + u[1];
    return f;
  };
  p->jac_ = [](const IVec&, const IVec&) {
    IMat J(2, 2);
    J << Interval(0.0), Interval(1.0), Interval(-1.0), Interval(0.0);
    return J;
  };
  p->G_ = [](const Vec&) { return Mat::Identity(2, 2); };
  p->jacu_ = [](const IVec&, const IVec&) {
    IMat J(2, 2);
    J << Interval(1.0), Interval(0.0), Interval(0.0), Interval(1.0);
    return J;
  };
  SetSquaredNormClf(*p);
  return p;
}

/// Planted violation: x' = u + b(x), b(x) = 2 max(0, 1 - 16 (x - 1/2)^2), U = [-1, 1], L = x^2.
/// For x in (3/8, 5/8) (where b > 1) every input increases L: no decay direction.
inline std::unique_ptr<CallbackProblem> MakePlantedViolation() {
  auto p = MakeScalarLinear(0.0, "planted");
  const auto bump = [](const IVec& x) {
    const Interval d = x[0] - Interval(0.5);
    return Interval(2.0) * max(Interval(0.0), Interval(1.0) - Interval(16.0) * Square(d));
  };
  p->f_ = [](const Vec& x, const Vec& u) -> Vec {
    const double d = x[0] - 0.5;
    return Vec::Constant(1, u[0] + 2.0 * std::max(0.0, 1.0 - 16.0 * d * d));
  };
  p->fi_ = [bump](const IVec& x, const IVec& u) -> IVec { return Vec::Zero(1).cast<Interval>() + u + IVec::Constant(1, bump(x)); };
  p->jac_ = [](const IVec& x, const IVec&) {
    const Interval d = x[0] - Interval(0.5);
    Interval j = Interval(-64.0) * d;
    // Outside the bump the derivative is 0; inside -64 d: the hull covers both.
    j = boost::numeric::hull(j, Interval(0.0));
    IMat J(1, 1);
    J(0, 0) = j;
    return J;
  };
  return p;
}

}  // namespace fbv::bounds::test

#pragma once
// Objectives with known extrema for the engine's tests and bench/engine_bench.cc, written as the
// quantities of docs/theory.md section 2.2 are (LipL as the norm of grad L, wbar in the
// mignitude form of a control-affine system).
#include <cmath>

#include "bounds/branch_and_bound.h"

namespace fbv::bounds::test {

/// M x for a point matrix and an interval vector (loops: the Eigen product of interval types is
/// ambiguous with boost's operators).
inline IVec Times(const Mat& M, const IVec& x) {
  IVec r(M.rows());
  for (int i = 0; i < M.rows(); ++i) {
    Interval s(0.0);
    for (int j = 0; j < M.cols(); ++j) s += Interval(M(i, j)) * x[j];
    r[i] = s;
  }
  return r;
}

/// LipL of a quadratic CLF L = x^T P x (P symmetric 2x2 or 3x3 given row-wise): f(x) = |2 P x| over
/// a ball, with the gradient H g / |g| (H = 2P, g = 2 P x) as the LipL search of
/// bounds/quantities.cc builds it, and the Hessian (H H - (H g)(H g)^T / |g|^2) / |g| (the third
/// derivatives of a quadratic L vanish). Sup over |x| <= R: 2 R lambda_max(P).
inline Objective GradientNormOfQuadratic(const Mat& P) {
  const int n = static_cast<int>(P.rows());
  const Mat H = 2.0 * P;
  const Mat HH = H * H;
  const auto grad_L = [H](const IVec& x) -> IVec { return Times(H, x); };
  Objective f;
  f.enclose = [grad_L, n](const IVec& x) {
    const IVec g = grad_L(x);
    Interval q(0.0);
    for (int i = 0; i < n; ++i) q += Square(g[i]);
    return sqrt(q);
  };
  f.gradient = [grad_L, H, n](const IVec& x) -> IVec {
    const IVec g = grad_L(x);
    Interval q(0.0);
    for (int i = 0; i < n; ++i) q += Square(g[i]);
    const Interval nrm = sqrt(q);
    if (!(nrm.lower() > 0.0)) return IVec();
    const IVec Hg = Times(H, g);
    IVec r(n);
    for (int i = 0; i < n; ++i) r[i] = Hg[i] / nrm;
    return r;
  };
  f.hessian = [grad_L, H, HH, n](const IVec& x) -> IMat {
    const IVec g = grad_L(x);
    Interval q(0.0);
    for (int i = 0; i < n; ++i) q += Square(g[i]);
    const Interval nrm = sqrt(q);
    if (!(nrm.lower() > 0.0)) return IMat();
    const IVec Hg = Times(H, g);
    IMat out(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) out(i, j) = (Interval(HH(i, j)) - Hg[i] * Hg[j] / q) / nrm;
    return out;
  };
  return f;
}

/// E4's LipL: L = |x|^2 on the ball of radius Rc = 1, sup |grad L| = 2 (docs/theory.md section 8).
inline Objective E4LipL() { return GradientNormOfQuadratic(Mat::Identity(2, 2)); }

/// wbar of a control-affine system x' = A x + b u, |u| <= 1, with L = x^T P x, in the mignitude
/// form: w(x) = -<grad L, A x> + |<b, grad L>| (the decay under the best input), with its Clarke
/// gradient and, where <b, grad L> keeps one sign on the box, its Hessian.
inline Objective WbarOfLinear(const Mat& A, const Vec& b, const Mat& P) {
  const int n = static_cast<int>(A.rows());
  const Mat P2 = 2.0 * P;
  // q(x) = -<2 P x, A x> = -x^T (P A + A^T P) x: gradient -M x, Hessian -M with M = 2 (P A + A^T P).
  const Mat M = 2.0 * (P * A + A.transpose() * P);
  const Vec cg = P2.transpose() * b;  // grad of c(x) = <b, 2 P x>
  Objective f;
  f.enclose = [=](const IVec& x) {
    const IVec g = Times(P2, x);
    const IVec Ax = Times(A, x);
    Interval q(0.0), c(0.0);
    for (int i = 0; i < n; ++i) {
      q -= g[i] * Ax[i];
      c += Interval(b[i]) * g[i];
    }
    return q + abs(c);
  };
  f.gradient = [=](const IVec& x) -> IVec {
    Interval c(0.0);
    const IVec g = Times(P2, x);
    for (int i = 0; i < n; ++i) c += Interval(b[i]) * g[i];
    const Interval s = c.lower() > 0.0 ? Interval(1.0) : c.upper() < 0.0 ? Interval(-1.0) : Interval(-1.0, 1.0);
    const IVec Mx = Times(M, x);
    IVec r(n);
    for (int i = 0; i < n; ++i) r[i] = -Mx[i] + s * Interval(cg[i]);
    return r;
  };
  f.hessian = [=](const IVec& x) -> IMat {
    Interval c(0.0);
    const IVec g = Times(P2, x);
    for (int i = 0; i < n; ++i) c += Interval(b[i]) * g[i];
    if (!(c.lower() > 0.0 || c.upper() < 0.0)) return IMat();
    IMat Hq(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) Hq(i, j) = Interval(-M(i, j));
    return Hq;
  };
  return f;
}

/// The double integrator x1' = x2, x2' = u with L = x1^2 + x1 x2 + 2 x2^2 (docs/peer notes' 2-D
/// case). On the annulus 0.1 <= |x| <= 1 the infimum of w is 7 (0.1)^2 / 17, attained on the
/// inner circle where the switching line x1 + 4 x2 = 0 crosses it (w = 7 x2^2 on that line).
inline Objective WbarDoubleIntegrator() {
  Mat A(2, 2), P(2, 2);
  A << 0, 1, 0, 0;
  P << 1, 0.5, 0.5, 2;
  return WbarOfLinear(A, Vec{{0.0, 1.0}}, P);
}
inline double WbarDoubleIntegratorInf(double inner) { return 7.0 * inner * inner / 17.0; }

/// x' = u, L = x^2 in 1-D: w(x) = 2 |x|, infimum 2 a over a <= |x| <= R.
inline Objective WbarIntegrator1D() {
  Mat A = Mat::Zero(1, 1), P = Mat::Identity(1, 1);
  return WbarOfLinear(A, Vec::Ones(1), P);
}

/// A chain of three integrators with L = x^T P x, P = [[3, 1, 0], [1, 2, 1], [0, 1, 2]] (a
/// 3-D wbar-like objective for the bench; no closed form).
inline Objective WbarChain3() {
  Mat A = Mat::Zero(3, 3), P(3, 3);
  A(0, 1) = 1;
  A(1, 2) = 1;
  P << 3, 1, 0, 1, 2, 1, 0, 1, 2;
  return WbarOfLinear(A, Vec{{0.0, 0.0, 1.0}}, P);
}

}  // namespace fbv::bounds::test

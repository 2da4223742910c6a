#pragma once
/// @file
/// The extended nonholonomic double integrator (ENDI) of the seed's case study and its
/// backstepping CLF, written once as templates over the scalar (docs/theory.md sections 6.1, 6.2, 6.4).
///
/// State x = (phi1, phi2, phi3, eta1, eta2) [x], input u = (u1, u2) in U = [-1, 1]^2:
///   phi1' = eta1, phi2' = eta2, phi3' = phi1 eta2 - eta1 phi2, eta1' = u1, eta2' = u2.
/// The phi-block with eta as input is the nonholonomic integrator (NI).
///
/// CLF (backstepping over the NI family), with c = cos(lambda), s = sin(lambda):
///   FTilde(phi; c, s) = phi1^2 + phi2^2 + 2 phi3^2 - 2 phi3 (phi1 c + phi2 s)
///   kappa1 = -2 phi1 + 2 phi3 c + 4 phi2 phi3 - 2 phi1 phi2 c - 2 phi2^2 s
///   kappa2 = -2 phi2 + 2 phi3 s - 4 phi1 phi3 + 2 phi1^2 c + 2 phi1 phi2 s
///   G(x; c, s) = FTilde + 1/2 [(eta1 - kappa1)^2 + (eta2 - kappa2)^2]
///   L(x) = min over lambda in [0, 2 pi) of G(x; cos lambda, sin lambda)   [L].
///
/// Every function takes c and s as separate scalars, so that an interval caller can pass
/// enclosures of cos and sin over a lambda cell (c and s then vary independently: a sound
/// over-approximation of the circle). T is double, Interval, FastInterval (inside an UpwardScope)
/// or a Dual over one of them; arrays are std::array so that no Eigen traits are needed for T.
///
/// Coefficient form (used by the fast minimisation and enclosure): kappa is affine in v = (c, s),
/// kappa = k0 + K v, so G = p0 + bF.v + 1/2 |r - K v|^2 with r = eta - k0:
///   p0 = phi1^2 + phi2^2 + 2 phi3^2,   bF = -2 phi3 (phi1, phi2),
///   k0 = (-2 phi1 + 4 phi2 phi3, -2 phi2 - 4 phi1 phi3),
///   K  = [[2 phi3 - 2 phi1 phi2, -2 phi2^2], [2 phi1^2, 2 phi3 + 2 phi1 phi2]].

#include <array>
#include <cmath>

#include "bounds/dual.h"
#include "bounds/interval.h"

namespace fbv::clf::endi {

inline constexpr int kNumStates = 5;
inline constexpr int kNumInputs = 2;

template <typename T>
using State = std::array<T, kNumStates>;
template <typename T>
using Input = std::array<T, kNumInputs>;

/// Square with the tight interval form for interval T.
template <typename T>
T Sq(const T& x) {
  using bounds::Square;
  if constexpr (std::is_same_v<T, double>) {
    return x * x;
  } else {
    return Square(x);
  }
}

/// ENDI dynamics f(x, u) (docs/theory.md 6.1). Control-affine: f = f0(x) + B u with B = [0; I2].
template <typename T>
State<T> Dynamics(const State<T>& x, const Input<T>& u) {
  return {x[3], x[4], x[0] * x[4] - x[3] * x[1], u[0], u[1]};
}

/// NI candidate FTilde(phi; lambda) = phi1^2 + phi2^2 + 2 phi3^2 - 2 phi3 (phi1 c + phi2 s)
/// (docs/theory.md 6.2). min over lambda of FTilde is the closed-form NI CLF LTilde.
template <typename T>
T FTilde(const T& p1, const T& p2, const T& p3, const T& c, const T& s) {
  return Sq(p1) + Sq(p2) + T(2.0) * Sq(p3) - T(2.0) * p3 * (p1 * c + p2 * s);
}

/// grad_phi FTilde = (2 phi1 - 2 phi3 c, 2 phi2 - 2 phi3 s, 4 phi3 - 2 phi1 c - 2 phi2 s).
template <typename T>
std::array<T, 3> GradFTilde(const T& p1, const T& p2, const T& p3, const T& c, const T& s) {
  return {T(2.0) * (p1 - p3 * c), T(2.0) * (p2 - p3 * s), T(4.0) * p3 - T(2.0) * (p1 * c + p2 * s)};
}

/// d FTilde / d lambda = 2 phi3 (phi1 s - phi2 c).
template <typename T>
T DFTildeDLambda(const T& p1, const T& p2, const T& p3, const T& c, const T& s) {
  return T(2.0) * p3 * (p1 * s - p2 * c);
}

/// The NI virtual control kappa(phi; lambda) = (kappa1, kappa2) (docs/theory.md 6.2):
///   kappa1 = -<grad FTilde, g1>, kappa2 = -<grad FTilde, g2>, g1 = (1, 0, -phi2), g2 = (0, 1, phi1).
template <typename T>
std::array<T, 2> Kappa(const T& p1, const T& p2, const T& p3, const T& c, const T& s) {
  const T k1 = T(-2.0) * p1 + T(2.0) * p3 * c + T(4.0) * p2 * p3 - T(2.0) * p1 * p2 * c -
               T(2.0) * Sq(p2) * s;
  const T k2 = T(-2.0) * p2 + T(2.0) * p3 * s - T(4.0) * p1 * p3 + T(2.0) * Sq(p1) * c +
               T(2.0) * p1 * p2 * s;
  return {k1, k2};
}

/// d kappa / d lambda = (2 phi1 phi2 s - 2 phi2^2 c - 2 phi3 s, -2 phi1^2 s + 2 phi1 phi2 c + 2 phi3 c).
template <typename T>
std::array<T, 2> DKappaDLambda(const T& p1, const T& p2, const T& p3, const T& c, const T& s) {
  return {T(2.0) * (p1 * p2 * s - Sq(p2) * c - p3 * s), T(2.0) * (p1 * p2 * c - Sq(p1) * s + p3 * c)};
}

/// G(x; lambda) = FTilde(phi; lambda) + 1/2 |eta - kappa(phi; lambda)|^2 [L].
template <typename T>
T G(const State<T>& x, const T& c, const T& s) {
  const auto k = Kappa(x[0], x[1], x[2], c, s);
  return FTilde(x[0], x[1], x[2], c, s) + (Sq(x[3] - k[0]) + Sq(x[4] - k[1])) / T(2.0);
}

/// grad_x G(x; lambda) = (grad_phi FTilde - J_kappa^T (eta - kappa), eta - kappa), with
/// J_kappa = d kappa / d phi (docs/theory.md 6.2).
template <typename T>
State<T> GradXG(const State<T>& x, const T& c, const T& s) {
  const T &p1 = x[0], &p2 = x[1], &p3 = x[2];
  const auto k = Kappa(p1, p2, p3, c, s);
  const auto gf = GradFTilde(p1, p2, p3, c, s);
  const T e1 = x[3] - k[0], e2 = x[4] - k[1];
  const T j11 = T(-2.0) - T(2.0) * p2 * c;
  const T j12 = T(4.0) * p3 - T(2.0) * p1 * c - T(4.0) * p2 * s;
  const T j13 = T(2.0) * c + T(4.0) * p2;
  const T j21 = T(4.0) * p1 * c + T(2.0) * p2 * s - T(4.0) * p3;
  const T j22 = T(2.0) * p1 * s - T(2.0);
  const T j23 = T(2.0) * s - T(4.0) * p1;
  return {gf[0] - (j11 * e1 + j21 * e2), gf[1] - (j12 * e1 + j22 * e2), gf[2] - (j13 * e1 + j23 * e2),
          e1, e2};
}

/// dG/dlambda = dFTilde/dlambda - <eta - kappa, d kappa / d lambda> (docs/theory.md 6.2).
template <typename T>
T DGDLambda(const State<T>& x, const T& c, const T& s) {
  const auto k = Kappa(x[0], x[1], x[2], c, s);
  const auto dk = DKappaDLambda(x[0], x[1], x[2], c, s);
  return DFTildeDLambda(x[0], x[1], x[2], c, s) - (x[3] - k[0]) * dk[0] - (x[4] - k[1]) * dk[1];
}

/// The coefficient form G = p0 + bF.v + 1/2 |r - K v|^2, v = (c, s) (see the file comment).
template <typename T>
struct Coefficients {
  T p0, bF1, bF2, r1, r2, K11, K12, K21, K22;
};

template <typename T>
Coefficients<T> CalcCoefficients(const State<T>& x) {
  const T &p1 = x[0], &p2 = x[1], &p3 = x[2];
  const T p12 = p1 * p2;
  Coefficients<T> k;
  k.p0 = Sq(p1) + Sq(p2) + T(2.0) * Sq(p3);
  k.bF1 = T(-2.0) * p3 * p1;
  k.bF2 = T(-2.0) * p3 * p2;
  k.r1 = x[3] + T(2.0) * p1 - T(4.0) * p2 * p3;
  k.r2 = x[4] + T(2.0) * p2 + T(4.0) * p1 * p3;
  k.K11 = T(2.0) * (p3 - p12);
  k.K12 = T(-2.0) * Sq(p2);
  k.K21 = T(2.0) * Sq(p1);
  k.K22 = T(2.0) * (p3 + p12);
  return k;
}

/// G from the coefficient form at v = (c, s).
template <typename T>
T EvalCoefficients(const Coefficients<T>& k, const T& c, const T& s) {
  return k.p0 + k.bF1 * c + k.bF2 * s +
         (Sq(k.r1 - k.K11 * c - k.K12 * s) + Sq(k.r2 - k.K21 * c - k.K22 * s)) / T(2.0);
}

/// dG/dlambda from the coefficient form at v = (c, s) (v' = (-s, c)).
template <typename T>
T EvalCoefficientsDLambda(const Coefficients<T>& k, const T& c, const T& s) {
  const T w1 = k.r1 - k.K11 * c - k.K12 * s, w2 = k.r2 - k.K21 * c - k.K22 * s;
  return k.bF2 * c - k.bF1 * s - w1 * (k.K12 * c - k.K11 * s) - w2 * (k.K22 * c - k.K21 * s);
}

/// Exact sample-and-hold flow of ENDI under constant u and constant disturbance q on [0, t]
/// (docs/theory.md 6.4): with a_i = phi_i(0), b_i = eta_i(0), beta_i = b_i + q_i,
/// gamma_i = (u_i + q_{3+i}) / 2:
///   phi_i(t) = a_i + beta_i t + gamma_i t^2, eta_i(t) = b_i + 2 gamma_i t,
///   phi3(t) = phi3(0) + (q3 + C0) t + C1 t^2 / 2 + C2 t^3 / 3,
///   C0 = a1 b2 - a2 b1, C1 = 2 (a1 gamma2 - a2 gamma1) + beta1 b2 - beta2 b1,
///   C2 = 2 (beta1 gamma2 - beta2 gamma1) + gamma1 b2 - gamma2 b1.
/// q = (q1, ..., q5) enters as x' = f(x, u) + q. T = double gives the flow (EndiProblem::Flow),
/// T = Interval an enclosure of the flows from boxes of x, u, q and t (EndiProblem::EncloseFlow):
/// every operation is an interval operation, so the double evaluation at any point of the boxes
/// lies in it.
template <typename T>
State<T> ExactFlow(const State<T>& x, const Input<T>& u, const State<T>& q, const T& t) {
  const T &a1 = x[0], &a2 = x[1], &b1 = x[3], &b2 = x[4];
  const T beta1 = b1 + q[0], beta2 = b2 + q[1];
  const T g1 = (u[0] + q[3]) / T(2.0), g2 = (u[1] + q[4]) / T(2.0);
  const T C0 = a1 * b2 - a2 * b1;
  const T C1 = T(2.0) * (a1 * g2 - a2 * g1) + beta1 * b2 - beta2 * b1;
  const T C2 = T(2.0) * (beta1 * g2 - beta2 * g1) + g1 * b2 - g2 * b1;
  const T t2 = Sq(t);
  return {a1 + beta1 * t + g1 * t2, a2 + beta2 * t + g2 * t2,
          x[2] + (q[2] + C0) * t + C1 * t2 / T(2.0) + C2 * t2 * t / T(3.0), b1 + T(2.0) * g1 * t,
          b2 + T(2.0) * g2 * t};
}

}  // namespace fbv::clf::endi

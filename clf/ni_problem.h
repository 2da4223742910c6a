#pragma once
/// @file
/// The nonholonomic integrator (NI) with its closed-form CLF (docs/theory.md 6.1, 6.2), as the built-in
/// problems `ni` (ENDI case-study parameters: S = sqrt(1.31), s = 0.4, delta = 0.25, r = alpha = 0.1)
/// and `e5` (docs/theory.md section 8: S = 1, s = 0.4, delta = 0.1, r = alpha = 0.1).
///
/// x = phi = (phi1, phi2, phi3) [x], u = omega in U = [-1, 1]^2, control-affine:
///   phi' = g1(phi) omega1 + g2(phi) omega2,  g1 = (1, 0, -phi2), g2 = (0, 1, phi1).
/// CLF, implemented in closed form (not as a numerical min over lambda):
///   LTilde(phi) = min over lambda of FTilde(phi; lambda) = (rho - |phi3|)^2 + phi3^2,
///   rho = sqrt(phi1^2 + phi2^2), attained at lambda_NI = atan2(phi2, phi1) + pi [phi3 < 0]
///   (docs/theory.md E17). ((3 - sqrt 5)/2) |phi|^2 <= LTilde <= 2 |phi|^2.
///
/// Gradients (Danskin over FTilde): at smooth points (rho > 0, phi3 != 0)
///   grad LTilde = (2 phi1 (1 - |phi3|/rho), 2 phi2 (1 - |phi3|/rho), 4 phi3 - 2 rho sign(phi3)).
/// Concave kinks: phi3 = 0, rho > 0: every lambda minimises; since <grad FTilde(lambda), theta> is
/// affine in (cos, sin) along (phi1, phi2), the two lambdas atan2(phi2, phi1) and +pi give the exact
/// Danskin minimum for every theta, and are reported. rho = 0, phi3 != 0: every lambda minimises;
/// 16 representative lambdas k pi / 8 are reported (exact for theta whose (theta1, theta2) points
/// along a multiple of pi/8, e.g. the corners of U; otherwise D_theta L is over-estimated by at most
/// 2|phi3||(theta1,theta2)|(1 - cos(pi/16))). phi = 0: gradient 0.
/// Box enclosure (Clarke): phi_i / rho is enclosed in [-1, 1] and sign(phi3) in [-1, 1] where the
/// box may touch a kink.

#include <array>
#include <memory>

#include "clf/closed_form_problem.h"

namespace fbv::clf {

/// The NI CLF LTilde(phi) = (rho - |phi3|)^2 + phi3^2 over any scalar.
template <typename T>
T EvalNiClf(const std::array<T, 3>& x) {
  using std::abs, std::sqrt;
  using bounds::Square;
  if constexpr (std::is_same_v<T, double>) {
    const double rho = std::hypot(x[0], x[1]);
    return (rho - abs(x[2])) * (rho - abs(x[2])) + x[2] * x[2];
  } else {
    const T rho = sqrt(Square(x[0]) + Square(x[1]));
    return Square(rho - abs(x[2])) + Square(x[2]);
  }
}

/// NI model for ClosedFormProblem.
struct NiModel {
  static constexpr int kN = 3;
  static constexpr int kM = 2;
  template <typename T>
  static std::array<T, 3> F(const std::array<T, 3>& x, const std::array<T, 2>& u) {
    return {u[0], u[1], x[0] * u[1] - x[1] * u[0]};
  }
  template <typename T>
  static T L(const std::array<T, 3>& x) {
    return EvalNiClf(x);
  }
};

/// The NI problem (see the file comment).
class NiProblem : public ClosedFormProblem<NiModel>,
                  public bounds::GradientNormEnclosure,
                  public bounds::DecayRateFeedback,
                  public bounds::FiniteStepRateBound {
 public:
  NiProblem(std::string name, bounds::ProblemDefaults defaults);
  /// Value, lambda minimisers (lambda_NI or the kink representatives) and active gradients.
  bounds::ClfPoint EvalL(const bounds::Vec& x) const override;
  /// |grad LTilde| in closed form (see the .cc): the norm of every limiting gradient, also at the
  /// kinks, so that LipL needs no gradient box per angle sector where boxes meet the phi3 axis.
  bounds::Interval EncloseGradientNorm(const bounds::IVec& box) const override;
  /// The lower end of docs/theory.md's w_NI = 2 sqrt((rho - |phi3|)^2 + rho^2 (2|phi3| - rho)^2) over
  /// the box: the decay of the feedback u(x) = -c(x) / |c(x)| (c of docs/theory.md 6.2), which lies in
  /// U and gives D_{f(x,u)} LTilde = -|c| = -w_NI at smooth points, and at most that at the
  /// concave kinks (docs/theory.md 6.2), so that w >= w_NI everywhere.
  double DecayRateLowerBound(const bounds::IVec& box) const override;
  /// w_NI's lower end minus delta (3 + sqrt 5)(1 + rho^2) / 2: with lambda* a minimiser at x and
  /// the same feedback u, L(x + delta f) <= FTilde(x + delta f; lambda*) = L(x) + delta <grad
  /// FTilde, f> + delta^2 f^T H f / 2 exactly (FTilde is quadratic in phi), <grad FTilde, f> =
  /// -w_NI, the Hessian's largest eigenvalue is 3 + sqrt 5 for every lambda, and
  /// |f|^2 <= |u|^2 (1 + rho^2) with |u| = 1 (see the .cc for the kinks).
  double FiniteStepRateLowerBound(const bounds::IVec& box, const bounds::Interval& delta) const override;

 protected:
  bounds::IVec GradientOver(const bounds::IVec& box) const override;
};

/// `ni` with the ENDI case-study parameters, `e5` with those of docs/theory.md section 8.
std::unique_ptr<bounds::Problem> MakeNiProblem();
std::unique_ptr<bounds::Problem> MakeE5Problem();

}  // namespace fbv::clf

#pragma once
/// @file
/// The worked examples E1-E4 of docs/theory.md section 8 as built-in problems (E5 is the NI, see
/// clf/ni_problem.h). Defaults for all: S = 1, s = 0.4, delta = 0.1, r = 0.1, alpha = 0.1.
///   e1: x' = u, U = [-1, 1], L = x^2 (w = 2|x|).
///   e2: x' = x/2 + u, U = [-1, 1], L = x^2 (w = 2|x| - x^2 for |x| < 2).
///   e3: x' = u, U = [-1, 1], L = |x| (decay 1 off 0; convex kink at 0).
///   e4: x' = A x + u, A = [[0, 1], [-1, 0]], U = [-1, 1]^2, L = |x|^2 (w = 2 |x|_1).
/// All are control-affine closed-form problems (clf/closed_form_problem.h).

#include <array>
#include <memory>

#include "bounds/problem.h"

namespace fbv::clf {

/// Models written once over the scalar.
struct E1Model {
  static constexpr bool kSmoothL = true;  ///< L = |x|^2 (ClosedFormProblem::EncloseHessian)
  static constexpr int kN = 1, kM = 1;
  template <typename T>
  static std::array<T, 1> F(const std::array<T, 1>&, const std::array<T, 1>& u) { return {u[0]}; }
  template <typename T>
  static T L(const std::array<T, 1>& x) { using bounds::Square; if constexpr (std::is_same_v<T, double>) return x[0] * x[0]; else return Square(x[0]); }
};
struct E2Model {
  static constexpr bool kSmoothL = true;  ///< L = |x|^2 (ClosedFormProblem::EncloseHessian)
  static constexpr int kN = 1, kM = 1;
  template <typename T>
  static std::array<T, 1> F(const std::array<T, 1>& x, const std::array<T, 1>& u) { return {x[0] / T(2.0) + u[0]}; }
  template <typename T>
  static T L(const std::array<T, 1>& x) { return E1Model::L(x); }
};
struct E3Model {
  static constexpr int kN = 1, kM = 1;
  template <typename T>
  static std::array<T, 1> F(const std::array<T, 1>&, const std::array<T, 1>& u) { return {u[0]}; }
  template <typename T>
  static T L(const std::array<T, 1>& x) { using std::abs; return abs(x[0]); }
};
struct E4Model {
  static constexpr bool kSmoothL = true;  ///< L = |x|^2 (ClosedFormProblem::EncloseHessian)
  static constexpr int kN = 2, kM = 2;
  template <typename T>
  static std::array<T, 2> F(const std::array<T, 2>& x, const std::array<T, 2>& u) { return {x[1] + u[0], u[1] - x[0]}; }
  template <typename T>
  static T L(const std::array<T, 2>& x) {
    using bounds::Square;
    if constexpr (std::is_same_v<T, double>) return x[0] * x[0] + x[1] * x[1]; else return Square(x[0]) + Square(x[1]);
  }
};

/// Factories for e1 ... e4.
std::unique_ptr<bounds::Problem> MakeE1Problem();
std::unique_ptr<bounds::Problem> MakeE2Problem();
std::unique_ptr<bounds::Problem> MakeE3Problem();
std::unique_ptr<bounds::Problem> MakeE4Problem();

}  // namespace fbv::clf

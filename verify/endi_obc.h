#pragma once
/// @file
/// ENDI's OBC as a 1-D search over lambda (docs/theory.md 3.3 [D]). The input enters only the eta
/// block, so with phi' := phi + delta (eta1, eta2, phi1 eta2 - eta1 phi2),
///   min over u in [-1,1]^2 of L(x + delta f(x,u))
///     = min over lambda of  FTilde(phi'; lambda) + 1/2 dist^2(kappa(phi'; lambda), eta + delta [-1,1]^2),
/// attained at u* = clip((kappa(phi'; lambda*) - eta) / delta, -1, 1) componentwise.
/// The lambda search is a uniform grid of 720 points plus golden-section refinement of the best
/// three grid minima. Thread-safe.

#include "bounds/problem.h"

namespace fbv::verify {

/// True for the built-in ENDI problem: it has the clf::EndiModel capability (found by type; a
/// problem file named `endi` does not have it, whatever its dynamics).
bool IsEndiProblem(const bounds::Problem& problem);

/// u* of ENDI's OBC at x (size 5) with Euler step delta; writes the reduced objective's minimum
/// (= L(x + delta f(x, u*)) up to the lambda search tolerance) into `value`.
bounds::Vec EndiObcInput(const bounds::Vec& x, double delta, double* value);

}  // namespace fbv::verify

#pragma once
/// @file
/// Pointwise decay rate of a CLF (docs/theory.md 2.3 [C]):
///   w(x) = -min over u in U of D_{f(x,u)} L(x),
/// with the lower Dini derivative by Danskin's theorem for min-type (and smooth) CLFs:
///   D_theta L(x) = min over the active gradients g of <g, theta>   (ClfPoint::active_gradients).
/// For a control-affine f = f0(x) + B(x) u with a box U the minimum over u is exact: for each
/// active gradient g, min_u <g, f0 + B u> = <g, f0> + sum_j min(c_j lo_j, c_j hi_j), c = B^T g,
/// attained at a vertex (sign pattern u_j = lo_j if c_j > 0, hi_j if c_j < 0; the box midpoint if
/// c_j = 0); then f(x, U) is convex, so the minimum over co f(x, U) is the same (docs/theory.md E8b).
/// Otherwise the minimum is taken over a finite candidate set (the vertices of U, a 5-point grid
/// per input when m <= 4, and the centre): the result is then a *candidate* (exact = false), an
/// under-estimate of w in general (a minimum over a subset is larger).
///
/// These are double computations (candidates, simulation, reports). For rigorous statements use
/// EncloseDiniWithInput: w(x) >= -D_{f(x,u)} L(x) for every fixed u, so
/// -EncloseDiniWithInput(p, box, u).upper() is a rigorous lower bound of w over the box.

#include "bounds/interval.h"
#include "bounds/problem.h"

namespace fbv::bounds {

/// The decay rate at one state.
struct DecayPoint {
  double w = 0.0;        ///< -min_u D_{f(x,u)} L(x)  [L]/[t]
  Vec u;                 ///< a minimising input
  double dini = 0.0;     ///< min_u D_{f(x,u)} L(x) = -w
  int active_index = 0;  ///< the active gradient attaining the minimum
  bool exact = false;    ///< true for control-affine f with box U (exact minimum over U)
  ClfPoint clf;          ///< L(x), lambda minimisers and active gradients used
};

/// Lower Dini derivative D_theta L(x) = min_i <g_i, theta> over the active gradients of `clf`.
/// NaN when there is no active gradient.
double LowerDini(const ClfPoint& clf, const Vec& theta);

/// w(x), a minimising u and the Dini derivative (see the file comment).
/// @throws std::invalid_argument when x has the wrong dimension.
DecayPoint DecayAt(const Problem& p, const Vec& x);

/// Rigorous enclosure of {D_{f(x,u)} L(x) : x in box} for the fixed input u (Problem::EncloseDini
/// with the point box u).
Interval EncloseDiniWithInput(const Problem& p, const IVec& box, const Vec& u);

}  // namespace fbv::bounds

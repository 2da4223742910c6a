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
/// DecayAt and MinimizeOverInputs are double computations (candidates, simulation, reports). For
/// rigorous statements use EncloseDecayRateOnBox (the mignitude bound, docs/theory.md 11.1), or
/// EncloseDiniWithInput: w(x) >= -D_{f(x,u)} L(x) for every fixed u in U, so
/// -EncloseDiniWithInput(p, box, u).upper() is a rigorous lower bound of w over the box.

#include <optional>
#include <vector>

#include "bounds/branch_and_bound.h"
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

// ---- The one implementation of "min over u in U of <g, f(x, u)>" (docs/theory.md 11.1) ---------

/// The minimum over u in U of <g, f(x, u)> at one state, with a minimiser.
struct InputMinimum {
  double value = 0.0;  ///< min over U of <g, f(x, u)> (exact), or over candidates (exact = false)
  Vec u;               ///< the minimising input (in U)
  bool exact = false;  ///< true for control-affine f: the vertex/centre rule is the exact minimum
};

/// The minimiser of the linear function u -> <c, u> over the box U, coordinate by coordinate:
/// u_j = lo_j where c_j > 0, hi_j where c_j < 0, the midpoint of U_j where c_j = 0 (or NaN).
Vec VertexInput(const std::vector<Interval>& U, const Vec& c);

/// The same rule for c known only as an interval vector (c_j(x) for x in a box): the vertex where
/// c_j has one sign over the box, the midpoint of U_j where it may vanish. For a control-affine f
/// this input attains -sum_j r_j mig(c_j) of the mignitude bound (docs/theory.md 11.1).
Vec MignitudeInput(const std::vector<Interval>& U, const IVec& c);

/// min over u in U of <g, f(x, u)>. Control-affine f = f0 + B u: <g, f(x, u*)> with
/// u* = VertexInput(U, B(x)^T g), which equals <g, f0 + B u0> - sum_j r_j |(B^T g)_j| for the centre
/// u0 and half-widths r of U (exact = true). Otherwise the minimum over the candidate set of the file
/// comment (exact = false, an over-estimate of the minimum).
/// @throws std::invalid_argument when x or g has the wrong dimension.
InputMinimum MinimizeOverInputs(const Problem& p, const Vec& x, const Vec& g);

/// Rigorous enclosure of {w(x) : x in box}, w(x) = -min_{u in U} D_{f(x,u)} L(x).
///   upper end: -lo EncloseDini(box, U) (the minimum over U is at least the box minimum);
///   lower end: the best of (a) the mignitude bound, for control-affine f with an interval B(X)
///   (Problem::JacobianFu) and one gradient box G: -hi <G, f(X, u0)> + sum_j r_j mig((B^T G)_j(X));
///   (b) -hi EncloseDini(box, u) for fixed inputs u in U: the mignitude input (vertex where
///   every piece's B^T g has one sign over the box, the centre of U_j elsewhere; signs from B(X)
///   when the model gives it, else from double values at the centre and the face centres, a
///   candidate choice only) and the vertex input along each active gradient at the centre;
///   (c) Problem::DecayRateLowerBound. Each is a rigorous lower bound (docs/theory.md 11.1), so
///   the maximum is one. With several gradient boxes only fixed inputs common to all pieces are
///   used: the contract of Problem::EncloseGradients (D_theta L(x) in the hull of <G_k, theta>)
///   does not allow one input per piece. Empty when L has no gradient enclosure on the box; the
///   lower end never exceeds the upper end.
Interval EncloseDecayRateOnBox(const Problem& p, const IVec& box);


// ---- Structure: radial reduction and the linear-quadratic bound (docs/theory.md 11.2-11.3) ------

/// A problem certified, from its own rigorous enclosures, to be x' = A x + B u with L(x) =
/// x^T H x / 2 on the ball of radius R and U symmetric about 0 (DetectLinearQuadratic).
struct LinearQuadratic {
  IMat A;                 ///< df/dx (point entries)
  IMat B;                 ///< the input matrix, B e_j enclosed by f(0, e_j r_j) / r_j
  IMat H;                 ///< the Hessian of L (point entries)
  std::vector<double> r;  ///< half-widths of U (U_j = [-r_j, r_j])
};

/// The structure of docs/theory.md 11.2, proved from enclosures on the ball of radius R: the
/// problem is control-affine, every U_j = [-r_j, r_j] with r_j > 0, JacobianFx over [-R, R]^n x U
/// and EncloseHessian over [-R, R]^n have point entries, f(0, 0) = 0, L(0) = 0 and grad L(0) = 0.
/// nullopt when any test fails (in particular for models without EncloseHessian).
std::optional<LinearQuadratic> DetectLinearQuadratic(const Problem& p, double R);

/// A rigorous lower bound of the least eigenvalue of every symmetric matrix in the interval
/// matrix N (an interval Cholesky factorisation of N - sigma I succeeds, sigma just below the
/// double estimate); -inf when no factorisation succeeds.
double LeastEigenvalueLowerBound(const IMat& N);

/// A rigorous lower bound of inf over |x| = t of w for a linear-quadratic problem (docs/theory.md
/// 11.3): t^2 lambda_min(-(H A + A^T H)/2 + sum_j kappa_j beta_j beta_j^T), beta_j = H B e_j,
/// kappa_j = r_j / (t |beta_j|) (|s| >= s^2 / T for |s| <= T). Also returns, in `candidate`, a
/// state of norm about t where w is near the bound (the least eigenvector).
double LinearQuadraticSphereBound(const LinearQuadratic& s, double t, Vec* candidate = nullptr);

/// Enclosure of wbar = inf of w over {inner <= |x| <= outer} (the wbar phase of
/// bounds/quantities.cc). For a linear-quadratic problem (DetectLinearQuadratic) with inner > 0:
/// the eigenvalue bound on the two boundary spheres (docs/theory.md 11.3) and, unless it already
/// meets the tolerance or the decision of `options`, branch and bound of EncloseDecayRateOnBox on
/// the two shells inner <= |x| <= inner (1 + 1e-9) and outer (1 - 1e-9) <= |x| <= outer only (the
/// radial reduction, docs/theory.md 11.2: the infimum over the annulus is the smaller of the two
/// shells'). Otherwise branch and bound on the annulus. Both ends rigorous, as for Minimize.
BnbResult MinimizeDecayRate(const Problem& p, double inner, double outer, const BnbOptions& options);

}  // namespace fbv::bounds

#pragma once
/// @file
/// Rigorous enclosure of one sample-and-hold period (docs/theory.md 10.3 "Flow enclosure" and
/// 10.5): the solutions of x' = f(x, u) + q(t) on [0, delta] from every x(0) in a box X, for
/// every input u in a box (a single input is a point box) and every measurable disturbance with
/// |q(t)| <= qbar (Euclidean; no smoothness of q is needed, since q enters only through its
/// integral, which lies in t * [-qbar, qbar]^n).
///
/// Method, per piece of length h of [0, delta] split into k pieces (substeps):
///  (a) an a-priori box P with X_i + [0, h] (f(P, u) + B_qbar) strictly inside P (Picard-Lindelof:
///      the solutions from X_i stay in P on [0, h]); P is grown by inflation until this holds;
///  (b) the displacement x(h) - x(0) in h f(x, u) + (h^2 / 2) J_f(P, u) (f(P, u) + B_qbar) + h B_qbar,
///      with h f(x, u) over X_i in the mean-value form f(c, u) + J_f(X_i, u) (X_i - c) (intersected
///      with the natural form), so that the width of the displacement is O(h width(X_i) + h^2),
///      not O(width(X_i));
///  (c) the pieces are chained: X_{i+1} = X + D_0 + ... + D_i, the total displacement is the sum.
/// (d) A problem with a closed-form flow (the ClosedFormFlow capability below, e.g. ENDI,
///      docs/theory.md 6.4) is enclosed by that flow at q = 0 in mean-value form plus a Gronwall
///      ball qbar (e^{K t} - 1) / K (K the infinity-norm bound of J_f over the a-priori box) for
///      the disturbance.
///
/// Every result is an outward-rounded enclosure; an empty (NaN) component means "not enclosed"
/// and `ok` is then false. Nothing here certifies by itself: the constructions compare the
/// enclosures with their bounds using Certainly* comparisons.

#include <optional>
#include <vector>

#include "bounds/problem.h"

namespace fbv::bounds::flow {

/// Capability of a problem whose flow at q = 0 and constant u has a closed form over interval
/// arguments (found with FindCapability<ClosedFormFlow>). Implementations must enclose, for every
/// x in `x`, u in `u` and t in `t` (t >= 0): the state Phi_t(x, u) of x' = f(x, u), and the
/// Jacobian d Phi_t / d x.
class ClosedFormFlow {
 public:
  virtual ~ClosedFormFlow() = default;
  /// Enclosure of {Phi_t(x, u)} over the boxes.
  virtual IVec EncloseNominalFlow(const IVec& x, const IVec& u, const Interval& t) const = 0;
  /// Enclosure of {d Phi_t(x, u) / dx} over the boxes (n x n).
  virtual IMat EncloseNominalFlowJacobian(const IVec& x, const IVec& u, const Interval& t) const = 0;
};

/// Options of EncloseFlow.
struct FlowOptions {
  /// Number of pieces k of [0, delta] (>= 1). When the a-priori box of a piece cannot be found,
  /// k is doubled up to max_substeps.
  int substeps = 1;
  int max_substeps = 256;
  /// Accuracy: k is at least delta * |J_f(X, u)|_inf / h_lipschitz (the second-order remainder of
  /// a piece is O((h |J_f|)^2)); 0 turns this off.
  double h_lipschitz = 0.25;
  /// Inflation rounds of the a-priori box per piece.
  int max_inflations = 25;
  /// Use the ClosedFormFlow capability when the problem has one.
  bool use_closed_form = true;
};

/// The enclosures of one period from the box X.
struct FlowEnclosure {
  bool ok = false;        ///< false: no a-priori box was found (the other members are empty)
  IVec apriori;           ///< P: contains x(t) for every t in [0, delta] (hull over the pieces)
  IVec displacement;      ///< contains x(delta) - x(0), the dependency on x(0) kept
  IVec excursion;         ///< contains x(t) - x(0) for every t in [0, delta]
  IVec endpoint;          ///< contains x(delta): (X + displacement) intersected with the chained box
  /// Per piece i of [t_i, t_{i+1}]: an a-priori box P_i of x(t) and an enclosure of x(t) - x(0)
  /// on the piece (the union is contained in apriori / excursion; finer for overshoot bounds).
  std::vector<IVec> piece_apriori, piece_excursion;
  int substeps = 0;       ///< pieces used
  bool closed_form = false;  ///< true when the ClosedFormFlow capability was used
};

/// Componentwise intersection of two enclosures of the same set; an empty (NaN) operand is "not
/// enclosed" and yields the other operand.
Interval Meet(const Interval& a, const Interval& b);
IVec Meet(const IVec& a, const IVec& b);
/// Componentwise hull (empty when either operand is empty, bounds::Hull).
IVec HullOf(const IVec& a, const IVec& b);
/// The box [-r, r]^n (the box hull of the Euclidean ball B_r).
IVec BallBox(int n, const Interval& r);
/// Midpoint (double) of a box.
Vec MidPoint(const IVec& x);
/// Largest width of the components of a box (NaN for an empty component).
double MaxWidth(const IVec& x);
/// J v for an interval matrix and vector (row by row, outward rounded).
IVec MatVec(const IMat& J, const IVec& v);
/// True when every component of `inner` lies in the interior of `outer` (finite ends).
bool StrictlyInside(const IVec& inner, const IVec& outer);

/// A-priori box for [0, h] from X (step (a)); nullopt when inflation does not close.
std::optional<IVec> APrioriBox(const Problem& p, const IVec& X, const IVec& u, const Interval& h,
                               const Interval& qbar, int max_inflations = 25);

/// Encloses one period [0, delta] from X under input box u and |q(t)| <= qbar.
FlowEnclosure EncloseFlow(const Problem& p, const IVec& X, const IVec& u, const Interval& delta,
                          const Interval& qbar, const FlowOptions& options = {});

}  // namespace fbv::bounds::flow

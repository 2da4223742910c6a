#pragma once
/// @file
/// What bounds/ and verify/ need of a problem: a system x' = f(x, u) with a compact input box U
/// and a CLF L. Built-in models (clf/) and problem files (clf/problem_file) implement it; every
/// algorithm of bounds/ and verify/ takes a `const Problem&` and nothing else.
///
/// Scalars: double for simulation and candidates, Interval for proofs. Implementations write the
/// model once as a template over the scalar (clf/) and expose it here.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "bounds/eigen_interval.h"
#include "bounds/interval.h"

namespace fbv::bounds {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using IVec = Eigen::Matrix<Interval, Eigen::Dynamic, 1>;
using IMat = Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic>;

/// Parameters of a problem's case study (docs/theory.md section 6.3 for ENDI, section 8 for E1-E5).
struct ProblemDefaults {
  double S = 1.0;       ///< starting radius [x]
  double s = 0.4;       ///< target radius [x]
  double delta = 0.1;   ///< sampling period [t]
  double r = 0.1;       ///< Dini-aiming radius [x]
  double alpha = 0.1;   ///< inf-convolution parameter
};

/// The CLF at one point, in double.
struct ClfPoint {
  double value = 0.0;
  /// Min-type CLFs: every minimising lambda within tolerance (empty for other CLFs).
  std::vector<double> lambda_minimizers;
  /// Gradients of the active smooth pieces at x (for min-type: grad_x G(x; lambda*) per
  /// minimiser). The lower Dini derivative is D_theta L(x) = min_i <g_i, theta> (Danskin).
  std::vector<Vec> active_gradients;
};

/// A system with input box and CLF. Thread-safe for concurrent const calls.
class Problem {
 public:
  virtual ~Problem() = default;

  /// Short name ("endi", "e3", or the `name:` of a problem file).
  virtual std::string name() const = 0;
  /// Human-readable formulas of f, L and U, for reports.
  virtual std::string description() const = 0;
  /// State dimension n and input dimension m.
  virtual int n() const = 0;
  virtual int m() const = 0;
  /// The compact input box U, one interval per input.
  virtual const std::vector<Interval>& input_box() const = 0;
  /// True when f(x, u) = f0(x) + G(x) u; then f(x, U) is convex (docs/theory.md E8b).
  virtual bool control_affine() const = 0;
  virtual ProblemDefaults defaults() const = 0;

  /// f(x, u) in double and over boxes (an enclosure of f(X, U')).
  virtual Vec F(const Vec& x, const Vec& u) const = 0;
  virtual IVec F(const IVec& x, const IVec& u) const = 0;
  /// Enclosure of df/dx over X x U' (n x n).
  virtual IMat JacobianFx(const IVec& x, const IVec& u) const = 0;
  /// G(x) of a control-affine f (n x m). @pre control_affine().
  virtual Mat InputMatrix(const Vec& x) const;
  /// Optional: enclosure of df/du over X x U' (n x m), for the centred form of Mtilde; nullopt
  /// (the default) when the model does not provide it.
  virtual std::optional<IMat> JacobianFu(const IVec& x, const IVec& u) const;

  /// L(x) with its active pieces.
  virtual ClfPoint EvalL(const Vec& x) const = 0;
  /// L(x) only (fast path; defaults to EvalL(x).value).
  virtual double L(const Vec& x) const { return EvalL(x).value; }
  /// Rigorous enclosure of {L(x) : x in box}.
  virtual Interval EncloseL(const IVec& box) const = 0;
  /// Rigorous enclosures of the gradients of the pieces of L that can be active somewhere in
  /// the box. For every x in the box, the Clarke gradient of L at x lies in the convex hull of
  /// the returned boxes, and D_theta L(x) lies in the hull of <g, theta> over them.
  virtual std::vector<IVec> EncloseGradients(const IVec& box) const = 0;
  /// Enclosure whose upper end bounds |xi| for every Clarke gradient xi of L at every x in the
  /// box, and whose lower end is at most the largest such |xi| (what LipL maximises). The default
  /// takes the norms of the boxes of EncloseGradients; models with a closed form of the gradient
  /// norm override it with a tighter one.
  virtual Interval EncloseGradientNorm(const IVec& box) const;
  /// Optional: enclosure of the Hessian of L over the box, for the centred form of LipL; only
  /// for a CLF that is twice continuously differentiable on the box (one smooth piece). nullopt,
  /// the default, when the model does not provide it.
  virtual std::optional<IMat> EncloseHessian(const IVec& box) const;
  /// Optional: a rigorous lower bound, over x in the box, of the decay rate
  /// w(x) = -min over u in U of D_{f(x,u)} L(x), from a feedback u(x) in U that the model chooses
  /// per state. For CLFs whose best input turns with the state (NI near the phi3 axis, where no
  /// constant input gives a box that meets the axis a negative Dini derivative). -inf, the
  /// default, when the model has none; the decay search then uses constant inputs per box only.
  virtual double DecayRateLowerBound(const IVec& box) const;
  /// Optional: a rigorous lower bound, over x in the box, of the finite-step decay rate
  /// max over u in U of -(L(x + delta f(x,u)) - L(x)) / delta for the sampling period `delta`
  /// (OBC's Assumption 2 check), from a model's feedback and second-order bound. -inf, the
  /// default, when the model has none.
  virtual double FiniteStepRateLowerBound(const IVec& box, const Interval& delta) const;
  /// Enclosure of {D_{f(x,u)} L(x) : x in box, u in ubox} (lower Dini derivative along f).
  /// The default combines EncloseGradients and F; models may override with tighter forms.
  virtual Interval EncloseDini(const IVec& box, const IVec& ubox) const;

  /// True when the problem has a closed-form sample-and-hold flow (ENDI, docs/theory.md 6.4).
  virtual bool has_exact_flow() const { return false; }
  /// x(t) from x(0) = x under constant u and constant disturbance q. @pre has_exact_flow().
  virtual Vec ExactFlow(const Vec& x, const Vec& u, const Vec& q, double t) const;
};

/// Optional capabilities of a problem are abstract classes that a problem class also derives from
/// (a closed-form flow, a model feedback, ...). They are found by type, never by name:
/// `if (const auto* flow = FindCapability<IntervalExactFlow>(p)) ...`. nullptr when absent.
template <class Capability>
const Capability* FindCapability(const Problem& p) {
  return dynamic_cast<const Capability*>(&p);
}

}  // namespace fbv::bounds

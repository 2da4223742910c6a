#pragma once
/// @file
/// What bounds/ and verify/ need of a problem: a system x' = f(x, u) with a compact input box U
/// (System), a CLF L (Clf), and optional capabilities. Built-in models (clf/) and problem files
/// (clf/problem_file) implement it; every algorithm of bounds/ and verify/ takes a
/// `const Problem&` and nothing else.
///
/// Three parts, each narrow:
///  - System: n, m, U, f in double and over boxes, df/dx; the control-affine structure is the
///    ControlAffine capability (System::control_affine() and InputMatrix() ask for it).
///  - Clf: L with its active pieces in double, and over boxes one call, EnclosePieces, that
///    returns per piece an enclosure of the value and of the gradient (and a slot for the Hessian).
///  - Capabilities: abstract classes a problem class also derives from (ExactFlow, ControlAffine,
///    JacobianFuEnclosure, ClfHessian, GradientNormEnclosure, DecayRateFeedback, FiniteStepRateBound). They
///    are found by type with FindCapability<C>(p), never by name; nullptr when absent.
///
/// Scalars: double for simulation and candidates, Interval for proofs. Implementations write the
/// model once as a template over the scalar (clf/) and expose it here.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <type_traits>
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

/// One smooth piece of L that can be active somewhere in a box, over that box.
struct PieceEnclosure {
  /// Encloses L(x) at every x of the box where this piece is active (the enclosure of L over the
  /// box is a valid one for every piece).
  Interval value;
  /// Encloses the piece's gradient over the box.
  IVec gradient;
  /// Encloses the piece's Hessian over the box, when the model provides one (ClfHessian and a
  /// single piece today); nullopt otherwise.
  std::optional<IMat> hessian;
};

/// The dynamics x' = f(x, u), u in the box U. Thread-safe for concurrent const calls.
class System {
 public:
  virtual ~System() = default;

  /// State dimension n and input dimension m.
  virtual int n() const = 0;
  virtual int m() const = 0;
  /// The compact input box U, one interval per input.
  virtual const std::vector<Interval>& input_box() const = 0;
  /// f(x, u) in double and over boxes (an enclosure of f(X, U')).
  virtual Vec F(const Vec& x, const Vec& u) const = 0;
  virtual IVec F(const IVec& x, const IVec& u) const = 0;
  /// Enclosure of df/dx over X x U' (n x n).
  virtual IMat JacobianFx(const IVec& x, const IVec& u) const = 0;

  /// True when f(x, u) = f0(x) + G(x) u (the ControlAffine capability); then f(x, U) is convex
  /// (docs/theory.md E8b).
  bool control_affine() const;
  /// G(x) of a control-affine f (n x m), from the ControlAffine capability.
  /// @throws std::logic_error when the system is not control-affine.
  Mat InputMatrix(const Vec& x) const;
  /// Enclosure of df/du over X x U' (n x m) from the JacobianFuEnclosure capability, for the centred
  /// form of Mtilde; nullopt without the capability or when its enclosure is not finite.
  std::optional<IMat> JacobianFu(const IVec& x, const IVec& u) const;
};

/// The CLF L. Thread-safe for concurrent const calls.
class Clf {
 public:
  virtual ~Clf() = default;

  /// L(x) with its active pieces.
  virtual ClfPoint EvalL(const Vec& x) const = 0;
  /// L(x) only (fast path; defaults to EvalL(x).value).
  virtual double L(const Vec& x) const { return EvalL(x).value; }
  /// Rigorous enclosure of {L(x) : x in box}.
  virtual Interval EncloseL(const IVec& box) const = 0;
  /// Rigorous enclosures of the gradients of the pieces of L that can be active somewhere in
  /// the box. For every x in the box, the Clarke gradient of L at x lies in the convex hull of
  /// the returned boxes, and D_theta L(x) lies in the hull of <g, theta> over them.
  /// (EnclosePieces returns the same gradients with the pieces' values.)
  virtual std::vector<IVec> EncloseGradients(const IVec& box) const = 0;
};

/// A system with input box and CLF. Thread-safe for concurrent const calls.
class Problem : public System, public Clf {
 public:
  /// Short name ("endi", "e3", or the `name:` of a problem file). For reports only: no algorithm
  /// chooses by name (capabilities are found by type, FindCapability).
  virtual std::string name() const = 0;
  /// Human-readable formulas of f, L and U, for reports.
  virtual std::string description() const = 0;
  virtual ProblemDefaults defaults() const = 0;

  /// The pieces of L that can be active somewhere in the box, each with value, gradient and
  /// (when available) Hessian enclosures. The default combines EncloseL, EncloseGradients and the
  /// ClfHessian capability (one piece); an empty vector when L has no enclosure over the box.
  virtual std::vector<PieceEnclosure> EnclosePieces(const IVec& box) const;
  /// Enclosure of {D_{f(x,u)} L(x) : x in box, u in ubox} (lower Dini derivative along f).
  /// The default combines EncloseGradients and F; models may override with tighter forms.
  virtual Interval EncloseDini(const IVec& box, const IVec& ubox) const;

  // Convenience queries of the optional capabilities (thin, non-virtual; each asks
  // FindCapability and gives the neutral answer when the capability is absent).

  /// Enclosure whose upper end bounds |xi| for every Clarke gradient xi of L at every x in the
  /// box, and whose lower end is at most the largest such |xi| (what LipL maximises): the
  /// GradientNormEnclosure capability when present, else the norms of the boxes of EncloseGradients.
  Interval EncloseGradientNorm(const IVec& box) const;
  /// The ClfHessian capability's enclosure; nullopt without it or when it is not finite.
  std::optional<IMat> EncloseHessian(const IVec& box) const;
  /// The DecayRateFeedback capability's lower bound; -infinity (a trivial lower bound) without it.
  double DecayRateLowerBound(const IVec& box) const;
  /// The FiniteStepRateBound capability's lower bound; -infinity (a trivial lower bound) without it.
  double FiniteStepRateLowerBound(const IVec& box, const Interval& delta) const;
  /// True when the problem has the ExactFlow capability.
  bool has_exact_flow() const;
  /// ExactFlow::Flow. @throws std::logic_error without the capability.
  Vec ExactFlow(const Vec& x, const Vec& u, const Vec& q, double t) const;
};

/// Base of every capability C: a problem class derives from C and implements its functions.
/// Provided(tag) lets a class that derives from C say that one of its instances lacks it (a
/// problem file whose f is not affine in u); the tag keeps the hooks of different capabilities
/// apart in a class that derives from several.
template <class C>
class CapabilityOf {
 public:
  virtual ~CapabilityOf() = default;
  /// True (the default) when this instance has the capability C.
  virtual bool Provided(const C* /*tag*/) const { return true; }
};

/// Finds capability C of a problem (or of its System or Clf part) by type; nullptr when the
/// problem's class does not derive from C or (for C derived from CapabilityOf<C>) the instance
/// does not provide it. The only place where a capability is looked up (the one dynamic_cast):
/// `if (const auto* flow = FindCapability<ExactFlow>(p)) ...`. C may also be a model class
/// (clf::EndiProblem) when a caller needs that model's own functions.
template <class C, class P>
const C* FindCapability(const P& p) {
  const C* c = dynamic_cast<const C*>(&p);
  if constexpr (std::is_base_of_v<CapabilityOf<C>, C>) {
    if (c != nullptr && !c->Provided(static_cast<const C*>(nullptr))) return nullptr;
  }
  return c;
}

/// Closed-form sample-and-hold flow (ENDI, docs/theory.md 6.4): x(t) from x(0) = x under
/// constant u and constant disturbance q (x' = f(x, u) + q), in double and over boxes.
class ExactFlow : public CapabilityOf<ExactFlow> {
 public:
  /// x(t); q of size 0 means q = 0.
  virtual Vec Flow(const Vec& x, const Vec& u, const Vec& q, double t) const = 0;
  /// Rigorous enclosure of {x(t) : x(0) in X, u in U', q in Q, t in T}; Q of size 0 means q = 0.
  virtual IVec EncloseFlow(const IVec& x, const IVec& u, const IVec& q, const Interval& t) const = 0;
};

/// f(x, u) = f0(x) + G(x) u.
class ControlAffine : public CapabilityOf<ControlAffine> {
 public:
  /// G(x) (n x m).
  virtual Mat InputMatrix(const Vec& x) const = 0;
};

/// Enclosure of df/du over X x U' (n x m), for the centred form of Mtilde. Non-finite entries
/// mean "no enclosure on this box".
class JacobianFuEnclosure : public CapabilityOf<JacobianFuEnclosure> {
 public:
  virtual IMat JacobianFu(const IVec& x, const IVec& u) const = 0;
};

/// Enclosure of the Hessian of L over a box, for the centred form of LipL; only for a CLF that
/// is twice continuously differentiable (one smooth piece). Non-finite entries mean "no
/// enclosure on this box".
class ClfHessian : public CapabilityOf<ClfHessian> {
 public:
  virtual IMat EncloseHessian(const IVec& box) const = 0;
};

/// A closed form of the gradient norm (see Problem::EncloseGradientNorm for the contract),
/// tighter than the norms of gradient boxes.
class GradientNormEnclosure : public CapabilityOf<GradientNormEnclosure> {
 public:
  virtual Interval EncloseGradientNorm(const IVec& box) const = 0;
};

/// A rigorous lower bound, over x in the box, of the decay rate w(x) = -min over u in U of
/// D_{f(x,u)} L(x), from a feedback u(x) in U that the model chooses per state. For CLFs whose
/// best input turns with the state (NI near the phi3 axis, where no constant input gives a box
/// that meets the axis a negative Dini derivative); without it the decay search uses constant
/// inputs per box only.
class DecayRateFeedback : public CapabilityOf<DecayRateFeedback> {
 public:
  virtual double DecayRateLowerBound(const IVec& box) const = 0;
};

/// A rigorous lower bound, over x in the box, of the finite-step decay rate
/// max over u in U of -(L(x + delta f(x,u)) - L(x)) / delta for the sampling period `delta`
/// (OBC's Assumption 2 check), from a model's feedback and second-order bound.
class FiniteStepRateBound : public CapabilityOf<FiniteStepRateBound> {
 public:
  virtual double FiniteStepRateLowerBound(const IVec& box, const Interval& delta) const = 0;
};

}  // namespace fbv::bounds

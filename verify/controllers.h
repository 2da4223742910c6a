#pragma once
/// @file
/// The three sample-and-hold feedbacks of the paper (docs/theory.md section 3), for any bounds::Problem:
///  - Dini aiming (DiA): z* in argmin over ||z - x|| = r of L(z), then u in argmin over U of
///    <f(x, u), x - z*> [Q eqn:Dini-aim-step-1/2];
///  - optimization-based control (OBC): u in argmin over U of L(x + delta f(x, u)) (Euler
///    prediction) [Q eqn:opt-bsd-ctrl-law];
///  - inf-convolution (InfC): y_alpha in argmin over y of L(y) + ||y - x||^2 / (2 alpha^2),
///    zeta_alpha = (x - y_alpha) / alpha^2, then u in argmin over U of <zeta_alpha, f(y_alpha, u)>
///    [Q section III-C].
///
/// Each has two solver paths:
///  - kGeneral: Ipopt (verify/ipopt_solver.h), multi-start and warm-started, for any f and L;
///    serialised by the global Ipopt mutex, so it gives no speed-up in parallel;
///  - kStructured: thread-safe and fast. Control-affine f with a box U makes the inner problems of
///    DiA and InfC bang-bang (docs/theory.md 3.2, 3.4); ENDI's OBC is a 1-D search over lambda
///    (docs/theory.md 3.3); the aiming point and the inf-convolution minimiser use multi-start
///    projected descent (docs/theory.md 6.5); other OBC problems use a grid over U plus pattern search.
/// Both are floating-point searches: their output is a candidate, never a certificate.

#include <memory>
#include <string>
#include <vector>

#include "bounds/problem.h"

namespace fbv::verify {

using bounds::Vec;

/// The paper's three methods.
enum class Method { kDia, kObc, kInfc };

/// "dia", "obc", "infc".
std::string MethodName(Method method);
/// Parses "dia" | "obc" | "infc" (case-insensitive). Throws bounds::UsageError otherwise.
Method ParseMethod(const std::string& name);
/// All three, in the paper's order (DiA, OBC, InfC).
std::vector<Method> AllMethods();

/// Which optimiser computes the feedback.
enum class SolverPath { kStructured, kGeneral };

/// "structured", "ipopt".
std::string SolverPathName(SolverPath path);

/// Parameters of a feedback.
struct ControllerParams {
  double delta = 0.1;  ///< sampling period [t] (OBC's Euler step)
  double r = 0.1;      ///< DiA aiming radius [x]
  double alpha = 0.1;  ///< InfC parameter, alpha^2 in [x]^2/[L]
  SolverPath path = SolverPath::kStructured;
  /// Extra pseudo-random starts of the non-convex searches (besides the deterministic ones).
  int extra_starts = 2;
};

/// What a feedback computed at the state it was given (the measurement x-hat under ME).
struct ControlStep {
  Vec u;                   ///< the input held on the sampling interval
  double objective = 0.0;  ///< DiA <f(x,u), x - z*>; OBC L(x + delta f(x,u)); InfC <zeta, f(y,u)>
  Vec z_star;              ///< DiA: the aiming point
  double V_r = 0.0;        ///< DiA: V_r(x) = L(z*) = min over the sphere
  Vec y_alpha;             ///< InfC: the inf-convolution minimiser
  Vec zeta;                ///< InfC: (x - y_alpha) / alpha^2
  double L_alpha = 0.0;    ///< InfC: L_alpha(x)
};

/// A feedback. Stateful (warm starts): use one instance per thread and per trajectory.
class Controller {
 public:
  virtual ~Controller() = default;
  /// The feedback at x.
  virtual ControlStep Compute(const Vec& x) = 0;
  /// Forgets the warm start (call between trajectories).
  virtual void Reset() = 0;
};

/// The feedback of `method` for `problem` (which must outlive it).
std::unique_ptr<Controller> MakeController(const bounds::Problem& problem, Method method,
                                           const ControllerParams& params);

// ---- The sub-problems, exposed for the lemma checks and the cross-check tests. ----

/// L(x) and one gradient of an active piece (central differences when the problem gives none).
double EvalLWithGradient(const bounds::Problem& problem, const Vec& x, Vec* grad);

/// u in argmin over U of <g, f(x, u)>; returns the minimum in `value`.
/// Structured: bang-bang for control-affine f (ties take the box centre), else grid plus pattern
/// search. General: Ipopt from the box centre and the vertices.
Vec MinimizeLinearOverU(const bounds::Problem& problem, const Vec& x, const Vec& g,
                        SolverPath path, double* value);

/// Dini-aiming point: argmin over the sphere ||z - x|| = r of L(z). `warm` (optional, may be
/// empty) is a previous unit direction z* - x. Returns z*; writes L(z*) into `value`.
Vec DiniAimPoint(const bounds::Problem& problem, const Vec& x, double r, SolverPath path,
                 int extra_starts, const Vec& warm, double* value);

/// Inf-convolution minimiser y_alpha(x) (searched in the ball ||y - x|| <= alpha sqrt(2 L(x)),
/// which contains every minimiser since L >= 0). `warm` is a previous offset y - x (may be empty).
/// Writes L_alpha(x) into `value`.
Vec InfConvolutionPoint(const bounds::Problem& problem, const Vec& x, double alpha,
                        SolverPath path, int extra_starts, const Vec& warm, double* value);

/// OBC input: argmin over U of L(x + delta f(x, u)); writes the minimum into `value`.
/// `warm` is a previous input (may be empty).
Vec ObcInput(const bounds::Problem& problem, const Vec& x, double delta, SolverPath path,
             const Vec& warm, double* value);

/// True when ObcInput's structured path uses an exact 1-D reduction for this problem (ENDI).
bool HasObcReduction(const bounds::Problem& problem);

/// Pointwise decay rate w(x) = -min over u in U of D_{f(x,u)} L(x) with Danskin's formula over the
/// active gradients (docs/theory.md 2.3), and a minimising input in `u` (may be null).
double PointwiseDecay(const bounds::Problem& problem, const Vec& x, Vec* u);

}  // namespace fbv::verify

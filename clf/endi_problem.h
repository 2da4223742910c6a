#pragma once
/// @file
/// The built-in problem `endi`: the seed's ENDI case study with the backstepping CLF
/// (docs/theory.md 6.1-6.3; model equations in clf/endi.h). Defaults S = sqrt(1.31), s = 0.4,
/// delta = 0.25, r = 0.1, alpha = 0.1; U = [-1, 1]^2; control-affine; exact flow (docs/theory.md 6.4).
///
/// L in double (exact): on the unit circle v = (cos lambda, sin lambda),
///   G = const + b.v + 1/2 v^T A v,   A = K^T K,  b = bF - K^T r   (clf/endi.h coefficient form),
/// so min over lambda is a trust-region subproblem on the circle. In the eigenbasis of A
/// (a1 <= a2, d = a2 - a1, g = components of b) the stationary points are y = -(g1/mu, g2/(d+mu))
/// with g1^2/mu^2 + g2^2/(d+mu)^2 = 1: the unique root mu >= 0 is the global minimiser (it can never
/// be a wrong local minimum); roots in (-d, 0) give the other local minimum when there is one;
/// g1 = 0 with |g2| < d is the "hard case" of two symmetric global minimisers. Each candidate is
/// polished by Newton on dG/dlambda of G(lambda) = beta0 + b1 c + b2 s + beta3 cos 2lambda +
/// beta4 sin 2lambda. Every minimiser within MinTypeOptions::value_rel_tol is returned. When G is
/// constant in lambda within tolerance (e.g. x = (0,0,1,0,0), where every lambda minimises) the
/// point is degenerate: `representatives` equally spaced lambdas (k 2pi/16) are returned and
/// EndiMinimum::degenerate is set.
///
/// L over a box (rigorous, fast): the trigonometric form with interval coefficients over the box,
/// evaluated in FastInterval inside an UpwardScope on a precomputed dyadic tree of lambda cells
/// (cos, sin, cos 2lambda, sin 2lambda enclosed once per cell), natural and mean-value forms in
/// lambda, an upper bound at the double minimiser of the box midpoint and at cell midpoints, and
/// pruning of cells whose lower bound exceeds the best upper bound.

#include <array>
#include <vector>

#include "clf/endi.h"
#include "clf/min_type_problem.h"

namespace fbv::clf {

/// Capability of the built-in ENDI model: the problem's f and L are exactly those of clf/endi.h
/// (n = 5, m = 2, U = [-1, 1]^2), so ENDI's closed forms apply (verify/endi_obc: its OBC as a 1-D
/// search over lambda; the paper's initial state). Found with bounds::FindCapability<EndiModel>,
/// never by the problem's name: a problem file named `endi` does not have it.
class EndiModel : public bounds::CapabilityOf<EndiModel> {};

/// Result of the exact double minimisation over lambda.
struct EndiMinimum {
  double value = 0.0;                 ///< L(x)
  std::vector<double> minimizers;     ///< lambdas in [0, 2 pi), sorted
  bool degenerate = false;            ///< G constant in lambda within tolerance
};

/// Exact global minimisation of G(x; .) over [0, 2 pi) (see the file comment).
/// @param all false: only the global minimiser (fast path for L), true: every minimiser within
///        rel_tol * (1 + |L|).
EndiMinimum MinimizeEndiG(const endi::State<double>& x, bool all, double rel_tol = 1e-9,
                          int representatives = 16);

/// For tests: the enclosures (lo, hi pairs) that the interval cover uses for the lambda cell
/// [2 pi k / N, 2 pi (k + 1) / N], N = 16 2^level: cos, sin, cos 2l, sin 2l over the cell, then the
/// same at its midpoint (8 pairs). Deep levels (>= 10) are derived from tabulated cells.
std::array<std::array<double, 2>, 8> EndiLambdaCellForTest(int level, long long k);

/// The ENDI problem. Thread-safe for concurrent const calls. Capabilities: ControlAffine
/// (B = [0; I2]), ExactFlow (docs/theory.md 6.4, clf/endi.h ExactFlow in double and over boxes)
/// and EndiModel (ENDI's own shortcuts, e.g. its OBC as a search over lambda).
class EndiProblem : public MinTypeProblem,
                    public bounds::ControlAffine,
                    public bounds::ExactFlow,
                    public EndiModel {
 public:
  EndiProblem() = default;

  std::string name() const override { return "endi"; }
  std::string description() const override;
  int n() const override { return endi::kNumStates; }
  int m() const override { return endi::kNumInputs; }
  const std::vector<bounds::Interval>& input_box() const override { return input_box_; }
  bounds::ProblemDefaults defaults() const override;

  bounds::Vec F(const bounds::Vec& x, const bounds::Vec& u) const override;
  bounds::IVec F(const bounds::IVec& x, const bounds::IVec& u) const override;
  bounds::IMat JacobianFx(const bounds::IVec& x, const bounds::IVec& u) const override;
  bounds::Mat InputMatrix(const bounds::Vec& x) const override;

  /// Exact minimisation (MinimizeEndiG with every minimiser).
  bounds::ClfPoint EvalL(const bounds::Vec& x) const override;
  /// Exact minimisation, global minimiser only.
  double L(const bounds::Vec& x) const override;
  /// Fast rigorous cover (see the file comment); EncloseL and EncloseGradients use it.
  LambdaCover EncloseCover(const bounds::IVec& box) const override;
  bounds::Interval EncloseL(const bounds::IVec& box) const override;
  std::vector<bounds::IVec> EncloseGradients(const bounds::IVec& box) const override;
  /// Enclosure of D_{f(x,u)} L(x) over box x ubox: [min lo, max hi] of <grad_x G(X; cell), f(X, U')>
  /// over the surviving cells (each cell separately, in FastInterval).
  bounds::Interval EncloseDini(const bounds::IVec& box, const bounds::IVec& ubox) const override;

  /// ExactFlow: clf/endi.h ExactFlow over double and over intervals (q of size 0: q = 0).
  bounds::Vec Flow(const bounds::Vec& x, const bounds::Vec& u, const bounds::Vec& q, double t) const override;
  bounds::IVec EncloseFlow(const bounds::IVec& x, const bounds::IVec& u, const bounds::IVec& q,
                           const bounds::Interval& t) const override;
  using bounds::Problem::ExactFlow;

  // Min-type interface (Lambda = [0, 2 pi], periodic), also used by the generic base algorithms.
  bounds::Interval lambda_range() const override;
  /// [0, down(2 pi)].
  bounds::Interval lambda_inner_range() const override;
  bool lambda_periodic() const override { return true; }
  double EvalG(const bounds::Vec& x, double lambda) const override;
  bounds::Vec EvalGradXG(const bounds::Vec& x, double lambda) const override;
  double EvalDGDLambda(const bounds::Vec& x, double lambda) const override;
  bounds::Interval EncloseG(const bounds::IVec& box, const bounds::Interval& lambda) const override;
  bounds::IVec EncloseGradXG(const bounds::IVec& box, const bounds::Interval& lambda) const override;
  bounds::Interval EncloseDGDLambda(const bounds::IVec& box, const bounds::Interval& lambda) const override;

 private:
  /// EncloseCover, also returning the surviving cells as (level, index) of the dyadic tree;
  /// `want_cells` false leaves LambdaCover::cells empty (EncloseL needs only the value).
  LambdaCover CoverImpl(const bounds::IVec& box, std::vector<std::pair<int, long long>>* kept,
                        bool want_cells) const;
  std::vector<bounds::Interval> input_box_{bounds::Interval(-1.0, 1.0), bounds::Interval(-1.0, 1.0)};
};

}  // namespace fbv::clf

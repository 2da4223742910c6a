#pragma once
/// @file
/// Base class for problems whose CLF is a parametric minimum (docs/theory.md 2.3, style.md 2 rule 5):
///   L(x) = min over lambda in Lambda of G(x; lambda),  Lambda = [lambda_lo, lambda_hi] compact,
/// with G C^1 in x. Subclasses provide G, grad_x G and dG/dlambda in double and as interval
/// enclosures; the base provides every bounds::Problem member about L:
///  - EvalL (double): global minimisation over lambda_inner_range() (values inside Lambda only)
///    by a dense grid plus a safeguarded golden-section / Newton refinement of *every* grid basin,
///    returning every minimiser whose value is within tolerance of the best (a candidate, not a
///    proof; every G it evaluates is G at a point of Lambda, so its value is >= L(x) up to the
///    rounding of the double evaluation);
///  - EncloseL (rigorous): the upper end is the least upper bound of G(box; lambda_j) over
///    sample points lambda_j proven to lie in Lambda (L <= G(., lambda_j) only there: the points
///    come from lambda_inner_range()); the lower end is the least lower bound of G(box; cell)
///    over a cover by cells of lambda_range(), an outward enclosure of Lambda. Cells are refined adaptively (natural
///    and mean-value forms in lambda) while they may hold the minimum; a cell whose lower bound
///    exceeds the best upper bound cannot hold a minimiser for any x in the box and is pruned;
///  - EncloseGradients: grad_x G over the surviving cells. By Danskin's theorem the Clarke
///    gradient of L at x lies in co{grad_x G(x; lambda) : lambda in Lambda*(x)} and every
///    minimiser lambda*(x), x in the box, lies in a surviving cell;
///  - EncloseDini: the default of bounds::Problem over these gradients.
/// Subclasses with more structure (ENDI: G is a degree-2 trigonometric polynomial in lambda)
/// override EvalL / EncloseL with exact or faster methods and keep the same contracts.
///
/// The problem-file engineer derives from this class for YAML `clf: min_over:` problems.

#include <utility>
#include <vector>

#include "bounds/interval.h"
#include "bounds/problem.h"

namespace fbv::clf {

/// Tuning of the generic min-type algorithms.
struct MinTypeOptions {
  int grid_points = 360;       ///< double minimisation grid over Lambda (docs/theory.md 6.5: >= 360)
  double value_rel_tol = 1e-9; ///< a minimiser is reported when G <= min + tol * (1 + |min|)
  int initial_cells = 32;      ///< cells of the first cover of Lambda (EncloseL)
  int max_depth = 20;          ///< bisection depth limit per initial cell
  int max_evaluations = 4000;  ///< budget of cell evaluations per enclosure
  int representatives = 16;    ///< lambdas reported when G is constant in lambda (degenerate)
};

/// The result of covering Lambda for one box.
struct LambdaCover {
  /// Rigorous enclosure of {L(x) : x in box}; empty (NaN ends) when an evaluation failed.
  bounds::Interval L;
  /// Cells of Lambda that may hold a minimiser lambda*(x) for some x in the box (sorted).
  std::vector<bounds::Interval> cells;
};

/// Abstract min-type problem. Thread-safe for concurrent const calls if the subclass is.
class MinTypeProblem : public bounds::Problem {
 public:
  /// An outward enclosure of Lambda = [a, b]: [down(a), up(b)] for ends that are not doubles
  /// (e.g. [0, up(2 pi)]). Lower bounds of the minimum cover it (docs/theory.md 2.3: the minimum
  /// over a superset is a lower bound); it may hold doubles outside Lambda.
  virtual bounds::Interval lambda_range() const = 0;
  /// An inward enclosure of Lambda: [up(a), down(b)], every double of it in Lambda (for ends that
  /// are doubles, Lambda itself). Upper bounds of the minimum (L(x) <= G(x; lambda) holds only for
  /// lambda in Lambda) and the double minimisation use only its points. Non-empty.
  virtual bounds::Interval lambda_inner_range() const = 0;
  /// True when G is periodic in lambda with period width(Lambda) (ENDI: 2 pi); the double
  /// minimisation then wraps around and does not treat the ends as boundary minimisers.
  virtual bool lambda_periodic() const { return false; }

  /// G(x; lambda) in double.
  virtual double EvalG(const bounds::Vec& x, double lambda) const = 0;
  /// grad_x G(x; lambda) in double.
  virtual bounds::Vec EvalGradXG(const bounds::Vec& x, double lambda) const = 0;
  /// dG/dlambda (x; lambda) in double. Default: central difference of EvalG.
  virtual double EvalDGDLambda(const bounds::Vec& x, double lambda) const;

  /// Enclosure of {G(x; l) : x in box, l in lambda}.
  virtual bounds::Interval EncloseG(const bounds::IVec& box, const bounds::Interval& lambda) const = 0;
  /// Enclosure of {grad_x G(x; l) : x in box, l in lambda}.
  virtual bounds::IVec EncloseGradXG(const bounds::IVec& box, const bounds::Interval& lambda) const = 0;
  /// Enclosure of {dG/dlambda (x; l)}; used for the mean-value form in lambda. The default
  /// returns the whole real line, which disables the mean-value form.
  virtual bounds::Interval EncloseDGDLambda(const bounds::IVec& box, const bounds::Interval& lambda) const;

  /// Global minimisation over Lambda in double (see the file comment). active_gradients holds
  /// grad_x G at every reported minimiser. When G is constant in lambda within tolerance (a
  /// degenerate point such as ENDI's (0,0,1,0,0)), `representatives` equally spaced lambdas are
  /// reported instead of a continuum.
  bounds::ClfPoint EvalL(const bounds::Vec& x) const override;
  /// Rigorous enclosure of L over the box (EncloseCover(box).L).
  bounds::Interval EncloseL(const bounds::IVec& box) const override;
  /// grad_x G over each cell of EncloseCover(box).cells.
  std::vector<bounds::IVec> EncloseGradients(const bounds::IVec& box) const override;

  /// The adaptive cover of Lambda for a box (see the file comment).
  virtual LambdaCover EncloseCover(const bounds::IVec& box) const;

  const MinTypeOptions& min_type_options() const { return options_; }
  void set_min_type_options(const MinTypeOptions& o) { options_ = o; }

 protected:
  /// Refines a candidate basin [a, b] of G(x; .) around m (golden section, then Newton polish on
  /// dG/dlambda when it stays inside [a, b]); returns (lambda, G). [a, b] may reach past
  /// lambda_inner_range() for a periodic G (a basin across the wrap point): G is evaluated, and
  /// lambda reported, only at points of lambda_inner_range() (each point wrapped by its width when
  /// lambda_periodic(), then clamped to it).
  std::pair<double, double> RefineBasin(const bounds::Vec& x, double a, double m, double b) const;

 private:
  MinTypeOptions options_;
};

}  // namespace fbv::clf

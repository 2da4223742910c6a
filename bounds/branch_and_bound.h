#pragma once
/// @file
/// Rigorous branch and bound: enclosures [lo, hi] of sup f and inf f over a region of R^d (a box,
/// or a ball / annulus in the leading coordinates times a box in the others).
///
/// Soundness: the region is covered by boxes; a box is dropped only when an outward-rounded test
/// shows that it misses the region, or when its upper bound is below a value attained at a point
/// certainly inside the region. `hi` is the largest upper bound of the remaining boxes, `lo` the
/// best value attained (lower end of the interval value at a point checked to lie in the region).
/// Both are rigorous whatever the stop reason; only the gap depends on the budget.
///
/// Forms: the natural enclosure supplied by the caller, intersected with a mean-value (centred)
/// form f(c) + <g_c, x - c> + <G(X) - g_c, X - c> when a gradient enclosure G is supplied. The
/// linear part is maximised over the box *and* over the ball / the half-space that contains the
/// box's part of the annulus, so that boxes crossing the boundary sphere get a second-order bound
/// (no first-order overshoot from box corners outside the ball). For Clarke-differentiable f
/// (min-type CLFs), G must enclose the Clarke gradients over the box (Lebourg's mean-value theorem).
///
/// Parallel: each round pops a batch of the best boxes, bisects them and evaluates the children on
/// all cores (oneTBB). The callbacks must be thread-safe (bounds::Problem is, for const calls).
///
/// Determinism: the batch size is fixed (BnbOptions::batch, not the number of threads), each child
/// is evaluated into its own slot, and the results are absorbed into the queue in the order of the
/// slots. So for callbacks that are functions of their argument, the result after a given number
/// of boxes (enclosure, witness, counts) is the same bit for bit with 1 or many threads and does
/// not depend on thread scheduling. Only the wall-clock budget depends on the machine: with
/// max_seconds = infinity a search stops on its tolerance, its decision or max_boxes alone, and
/// two runs on any machine give identical results (tests/bounds/branch_and_bound_test.cc).
///
/// Progress: with BnbOptions::progress, each search is one phase (`progress_label`, counted in
/// boxes out of max_boxes, ETA from the box and time budgets) and each round updates the count
/// and the gap hi - lo from the round's thread (one relaxed store and one clock read per round).

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bounds/problem.h"

namespace fbv::bounds {

class Progress;

/// A constraint lo <= h(x) <= hi of a region (for example a sublevel band {a <= L(x) <= b},
/// docs/theory.md section 10). `h` must return a rigorous enclosure of {h(x) : x in box}; an empty
/// or NaN enclosure never discards a box (and never certifies that a point lies in the region).
struct LevelConstraint {
  std::string name;                          ///< for messages ("L band")
  std::function<Interval(const IVec&)> h;    ///< enclosure of h over a box (point boxes included)
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  /// False when the outward-rounded enclosure of h over b misses [lo, hi].
  bool PossiblyMeets(const IVec& b) const;
  /// True when h at the point is certainly in [lo, hi].
  bool CertainlyContains(const Vec& p) const;
};

/// The search region: `box`, intersected with {inner <= |x_{0..ball_dims-1}| <= outer} unless
/// kind is kBox, and with every level constraint. Radii in the units of those coordinates ([x]).
struct Region {
  enum class Kind { kBox, kBall, kAnnulus };
  Kind kind = Kind::kBox;
  IVec box;
  int ball_dims = 0;
  double inner = 0.0;
  double outer = 0.0;
  /// Further constraints lo <= h(x) <= hi (sublevel bands); empty for the plain geometric regions.
  std::vector<LevelConstraint> constraints;

  /// {|x| <= R} in R^n, times `extra` (e.g. the input box U) in the trailing coordinates.
  static Region Ball(int n, double R, const std::vector<Interval>& extra = {});
  /// {inner <= |x| <= outer} in R^n, times `extra`.
  static Region Annulus(int n, double inner, double outer, const std::vector<Interval>& extra = {});
  /// A plain box.
  static Region Box(const IVec& box);
  /// This region intersected with {lo <= h(x) <= hi}.
  Region With(LevelConstraint c) const;

  /// False when an outward-rounded test proves that `b` misses the region.
  bool PossiblyMeets(const IVec& b) const;
  /// True when the point is certainly in the region (outward-rounded test).
  bool CertainlyContains(const Vec& p) const;
  /// Validates radii and dimensions; a message for bad input, nullopt when fine.
  std::optional<std::string> Validate() const;
};

/// What branch and bound needs of the function f.
struct Objective {
  /// Enclosure of {f(x) : x in box} (natural form). Required. NaN/empty is allowed and makes the
  /// enclosure unbounded on that box.
  std::function<Interval(const IVec&)> enclose;
  /// Optional: enclosure of the (Clarke) gradient of f over the box, one entry per coordinate.
  std::function<IVec(const IVec&)> gradient;
  /// Optional: rigorous enclosure of f at a point (default: enclose of the point box).
  std::function<Interval(const Vec&)> at_point;
  /// Optional: enclosure of the Hessian of f over the box (d x d, symmetric in value: entry (i, j)
  /// encloses d^2 f / dx_i dx_j at every point of the box). Used by the second-order (Taylor) form
  /// f(c) + g(c).(x - c) + 1/2 (x - c)^T H(X) (x - c) when BnbOptions::form selects it; with
  /// `gradient` it also tightens the centred form. Only for C^2 functions on the box; a
  /// nonsmooth f (min-type CLF) must leave it empty or return an empty/NaN matrix on boxes where
  /// it is not C^2 (the engine then falls back to the first-order forms on that box).
  std::function<IMat(const IVec&)> hessian;
  /// Optional: rigorous enclosure of the gradient at a point (for the Taylor form's g(c); default:
  /// `gradient` of the point box).
  std::function<IVec(const Vec&)> gradient_at_point;
};

/// Budgets and tolerances. Defaults suit quick runs; callers pass their own.
struct BnbOptions {
  double abs_tol = 1e-12;     ///< stop when hi - lo <= abs_tol ...
  double rel_tol = 1e-6;      ///< ... or hi - lo <= rel_tol * max(|lo|, |hi|)
  long max_boxes = 2000000;   ///< box budget (boxes evaluated; checked before each round of 2 batch)
  double max_seconds = 10.0;  ///< wall-clock budget; infinity: none (deterministic, see file comment)
  double min_width = 1e-13;   ///< boxes whose widest side is narrower are not bisected
  int batch = 64;             ///< boxes bisected per parallel round
  bool parallel = true;       ///< use all cores (oneTBB)
  bool mean_value = true;     ///< use the centred form when a gradient is supplied
  /// Decision mode. Maximize: stop as soon as sup < threshold is proved (hi < threshold) or
  /// refuted (lo >= threshold). Minimize: inf > threshold proved, or refuted (hi <= threshold).
  std::optional<double> threshold;
  /// One-sided early stop. Maximize: stop once a point value >= this is attained (lo >= it).
  /// Minimize: once a point value <= this is attained (hi <= it). Used to stop at a counterexample.
  std::optional<double> stop_at_point;
  /// Optional progress reporter (not owned; bounds/progress.h). Informational only.
  Progress* progress = nullptr;
  /// The phase name shown on the progress line (e.g. the quantity being enclosed).
  std::string progress_label = "branch-and-bound";
};

/// Why the search stopped.
enum class BnbStop { kConverged, kDecided, kBoxBudget, kTimeBudget, kNotBisectable, kEmptyRegion };
std::string ToString(BnbStop stop);

/// Which budget ended a computation made of one or more searches ("boxes first, seconds second").
/// kConverged: no budget did (every search converged, was decided, or ran out of bisectable boxes;
/// BnbStop says which). kBoxes: a box budget did (reproducible: the same on every machine).
/// kSeconds: the wall clock did (the result depends on the machine and its load).
enum class BudgetStop { kNotRun, kConverged, kBoxes, kSeconds };
/// "not run", "converged", "boxes", "seconds".
std::string ToString(BudgetStop stop);
/// kBoxes for kBoxBudget, kSeconds for kTimeBudget, kConverged otherwise.
BudgetStop BudgetOf(BnbStop stop);
/// The one to report for a computation made of two parts: not run < converged < boxes < seconds
/// (one part stopped by the clock makes the whole depend on it).
BudgetStop Worse(BudgetStop a, BudgetStop b);

/// Result of Maximize / Minimize: an enclosure of sup (or inf) of f over the region.
struct BnbResult {
  Interval enclosure{0.0};        ///< [lo, hi] containing the sup (inf); rigorous on both ends
  std::optional<Vec> witness;     ///< point in the region attaining the best bound found
  Interval witness_value{0.0};    ///< enclosure of f at the witness
  long boxes_processed = 0;       ///< boxes evaluated
  long max_queue = 0;             ///< largest number of boxes waiting
  double seconds = 0.0;           ///< wall time
  bool nan_seen = false;          ///< some enclosure was NaN/empty (the bound is then infinite)
  BnbStop stop = BnbStop::kConverged;
  /// True when both ends are finite numbers.
  bool finite() const { return IsFinite(enclosure); }
};

/// Enclosure of sup_{x in region} f(x). Throws std::invalid_argument for an invalid region.
BnbResult Maximize(const Objective& f, const Region& region, const BnbOptions& options);
/// Enclosure of inf_{x in region} f(x). Throws std::invalid_argument for an invalid region.
BnbResult Minimize(const Objective& f, const Region& region, const BnbOptions& options);

}  // namespace fbv::bounds

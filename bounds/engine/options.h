#pragma once
/// @file
/// Budgets, tolerances and policies of a branch-and-bound search, and its result.

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bounds/engine/policies.h"

namespace fbv::bounds {

class Progress;

/// Budgets and tolerances. Defaults suit quick runs; callers pass their own.
struct BnbOptions {
  double abs_tol = 1e-12;     ///< stop when hi - lo <= abs_tol ...
  double rel_tol = 1e-6;      ///< ... or hi - lo <= rel_tol * max(|lo|, |hi|)
  long max_boxes = 2000000;   ///< box budget (boxes evaluated; checked before each round of 2 batch)
  double max_seconds = 10.0;  ///< wall-clock budget; infinity: none (deterministic, see file comment)
  double min_width = 1e-13;   ///< boxes whose widest side is narrower are not bisected
  int batch = 64;             ///< boxes bisected per parallel round
  bool parallel = true;       ///< use all cores (oneTBB) when a round's work pays for it
  /// A round is evaluated on several threads only when its estimated work (children times the
  /// mean CPU seconds per box of the last serial round, measured on the calling thread; every
  /// 64th round of a parallel run is serial to measure again) is at least this; cheaper rounds
  /// run serially, where waking the workers costs more than they save (bench/engine_bench.cc,
  /// BM_BreakEven). The choice never changes a result (fixed batches, slot order), only the
  /// time. 0: parallel whenever `parallel` is set.
  double parallel_min_round_seconds = 2e-4;
  bool mean_value = true;     ///< false: natural form only (overrides `form`)
  /// The bounding form (bounds/engine/policies.h). Default: today's centred form.
  BoundingForm form = BoundingForm::kCentred;
  /// The bisection rule. Default: the widest side.
  Splitter splitter = Splitter::kWidest;
  /// Contractors applied in order to each box before it is bounded (none by default).
  std::vector<std::shared_ptr<const Contractor>> contractors;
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
  long parallel_rounds = 0;       ///< rounds evaluated on several threads (informational)
  long serial_rounds = 0;         ///< rounds evaluated on the calling thread (informational)
  /// True when both ends are finite numbers.
  bool finite() const { return IsFinite(enclosure); }
};

}  // namespace fbv::bounds

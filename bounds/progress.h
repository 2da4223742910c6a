#pragma once
/// @file
/// Progress lines on stderr for long runs (branch and bound, --find-S, reproduce).
///
/// One line, rewritten in place with '\r', at most every `min_interval_seconds`:
///
///   [branch-and-bound] 1234/5000 boxes (24.7%)  gap 3.1e-04  elapsed 12s  ETA 37s
///   [find-S step 3/10, S = 0.75, last CERTIFIED | wbar] 5120/4000000 boxes (0.1%)  gap 2.00e-03  elapsed 1s  ETA 2s
///   [reproduce] 480/1920 runs (25.0%)  elapsed 10s  ETA 30s  cells 24/96
///
/// The optional context (SetContext, e.g. the --find-S step) is a prefix that survives SetPhase;
/// the optional detail (SetDetail) is a suffix that SetPhase clears. With a time budget
/// (SetTimeBudget) the ETA is the smaller of the count estimate and the budget left, so a search
/// whose box budget is far away still shows when its time budget ends.
///
/// Silent when `quiet` is true or when stderr is not a terminal (isatty), so that logs, pipes
/// and CI output stay clean. All members are thread-safe: worker threads call Advance() while
/// one thread may call SetPhase()/SetGap(); printing takes a try-lock, so a worker never waits
/// for another worker's print, and the counters are relaxed atomics (no lock on the hot path).
/// When disabled, every call returns after one branch on a constant member. Lines are
/// rate-limited (one per `min_interval_seconds`, SetPhase included, except the very first line)
/// and, on a terminal, cut to its width so that '\r' can rewrite them.
///
/// Usage:
///
///   bounds::Progress progress({.quiet = options.quiet});
///   progress.SetPhase("branch-and-bound", boxes.size(), "boxes");
///   ... in workers: progress.Advance();  progress.AddTotal(2);  // after a bisection
///   ... progress.SetGap(upper - lower);
///   progress.Finish();   // clears the line (the destructor does it too)
///
/// Cancellation: with Options::cancel, SetPhase, SetDone, SetGap and SetContext (the calls a run
/// makes from the thread that drives it, e.g. once per branch-and-bound round) ask the callback
/// at most every `cancel_interval_seconds` and throw bounds::Cancelled (bounds/errors.h) when it
/// returns true; the Python module stops a run on Ctrl-C this way. Advance never throws (worker
/// threads call it). Printing and cancellation are independent: a quiet Progress can cancel.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace fbv::bounds {

/// A snapshot of the progress state, as printed. `total` == 0 means "unknown".
struct ProgressSnapshot {
  std::string context;            ///< prefix that outlives phases (e.g. the --find-S step), or ""
  std::string phase;              ///< e.g. "branch-and-bound", "find-S", "reproduce"
  std::string unit;               ///< what is counted, e.g. "boxes", "cells", "states"
  std::uint64_t done = 0;         ///< items finished in this phase
  std::uint64_t total = 0;        ///< items in this phase (0: unknown)
  std::optional<double> gap;      ///< current gap (e.g. upper minus lower bound), if set
  double elapsed_seconds = 0.0;   ///< wall time since the phase began
  std::optional<double> time_budget_seconds;  ///< the phase's wall-clock budget, if any
  std::string detail;             ///< suffix of this phase (e.g. "cells 12/48"), or ""
};

/// The text of one progress line (no '\r', no newline). Pure; exposed for tests.
/// The estimated time left is elapsed * (total - done) / done when total > 0 and done > 0,
/// capped by time_budget - elapsed when there is a time budget (the budget alone gives the ETA
/// when the count cannot); percentages and the gap use a few significant digits (informational,
/// not certified).
std::string FormatProgressLine(const ProgressSnapshot& snapshot);

/// "850ms", "12s", "3m05s", "2h07m": a duration for people.
std::string FormatDuration(double seconds);

/// Rate-limited, thread-safe progress reporter for one run (see the file comment).
class Progress {
 public:
  /// Where lines go and when they are printed.
  struct Options {
    bool quiet = false;                 ///< --quiet: print nothing
    double min_interval_seconds = 0.25; ///< at most one line per interval
    /// Print even when stderr is not a terminal (for tests with a custom `sink`).
    bool force = false;
    /// Receives each line (with its leading '\r' and, from Finish(), trailing "\n" or clearing);
    /// default: write to stderr and flush.
    std::function<void(std::string_view)> sink;
    /// Longest line printed (longer ones are cut); 0: the terminal's width when printing to a
    /// terminal, no limit otherwise.
    std::size_t max_width = 0;
    /// Asked whether to stop the run (see the file comment); called from the driving thread only.
    std::function<bool()> cancel;
    /// At most one call of `cancel` per interval.
    double cancel_interval_seconds = 0.05;
  };

  /// Disabled when options.quiet, or when stderr is not a terminal and !options.force.
  explicit Progress(Options options);
  Progress() : Progress(Options{}) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  /// Calls Finish().
  ~Progress();

  /// True when lines are printed.
  bool enabled() const { return enabled_; }

  /// Starts a new phase: resets done, gap and the phase clock; total 0 means unknown.
  void SetPhase(std::string_view phase, std::uint64_t total = 0, std::string_view unit = "items");
  /// Marks `n` more items done (thread-safe, cheap); may print.
  void Advance(std::uint64_t n = 1);
  /// Sets the number of items done (for callers that count themselves); may print.
  void SetDone(std::uint64_t done);
  /// Adds `n` items to the total (branch and bound: a bisection adds boxes).
  void AddTotal(std::uint64_t n);
  /// Sets the total (0: unknown).
  void SetTotal(std::uint64_t total);
  /// Sets the gap shown on the line (e.g. upper minus lower bound of the quantity being refined).
  void SetGap(double gap);
  /// Sets the wall-clock budget of the current phase (seconds from its start) for the ETA.
  void SetTimeBudget(double seconds);
  /// Sets the prefix shown before the phase on every line until changed ("" removes it).
  void SetContext(std::string_view context);
  /// Sets the suffix of the current phase ("" removes it; SetPhase clears it).
  void SetDetail(std::string_view detail);
  /// The current state.
  ProgressSnapshot Snapshot() const;
  /// Clears the progress line (so the next stderr message starts on a clean line). Idempotent.
  void Finish();

 private:
  void MaybePrint(bool force_now);
  /// Throws bounds::Cancelled when options.cancel says so (rate-limited).
  void CheckCancel();
  ProgressSnapshot SnapshotLocked() const;
  void Emit(std::string_view text);

  bool enabled_ = false;
  double min_interval_seconds_ = 0.25;
  std::function<void(std::string_view)> sink_;
  std::atomic<std::uint64_t> done_{0};
  std::atomic<std::uint64_t> total_{0};
  std::atomic<std::int64_t> next_print_ns_{0};
  std::function<bool()> cancel_;
  std::int64_t cancel_interval_ns_ = 0;
  std::atomic<std::int64_t> next_cancel_ns_{0};
  std::atomic<bool> printed_once_{false};
  std::size_t max_width_ = 0;
  mutable std::mutex mutex_;  ///< guards the strings, gap_, budget_, start_, printed_, last_width_
  std::string context_;
  std::string detail_;
  std::optional<double> budget_;
  std::string phase_;
  std::string unit_ = "items";
  std::optional<double> gap_;
  std::chrono::steady_clock::time_point start_;
  bool printed_ = false;
  std::size_t last_width_ = 0;
};

}  // namespace fbv::bounds

#pragma once
/// @file
/// The empirical limit (issue 12 item 4, docs/reproduction.md "Empirical limits"): for given ebar
/// and qbar the largest sampling period delta, or for given delta the largest ebar, at which every
/// simulated run from ||x0|| = S still reaches the target ball B_s and stays in it, under the
/// worst-case noise of WorstCaseNoise (verify/simulate.h) by default.
///
/// Search: a geometric scan from `lo` (factor `scan_factor`) until the first value at which some run
/// fails, then bisection between the last passing and the first failing value down to `rel_tol`.
/// The reported limit is the last passing value: the end of the first passing stretch above `lo`
/// (the loop need not be monotone in delta; values beyond the first failure are not looked at).
/// Every evaluation uses the same seeds (initial states and noise depend only on (seed, run, step)),
/// so the result is deterministic.
///
/// A simulation can refute a certificate, never prove one: a certified delta (or ebar) above the
/// empirical limit at the same (S, s, ebar, qbar) means a simulated run that leaves the certified
/// claim, i.e. a bug. ConservatismRatio is certified / empirical, <= 1 for a sound certificate.
///
/// Closed form (E1: x' = u, U = [-1, 1], L = x^2, OBC u = clip(-x^/delta, -1, 1)): for qbar < 1 the
/// worst case one step can reach from anywhere near the target is |x_{k+1}| = ebar + delta qbar
/// (a deadbeat step on the measurement x^ = x + e lands at -e + delta q; a full step of length
/// delta from |x| <= ebar + delta qbar does not get further), and the greedy adversary reaches it
/// from |x0| = S in at most a few steps. So the runs stay in B_s iff ebar + delta qbar <= s:
/// delta_limit = (s - ebar) / qbar (no limit when qbar = 0: the loop converges for every delta),
/// ebar_limit = s - delta qbar. The one-step certificate of docs/theory.md 10.3 (decrease of L on
/// the band) needs delta < 2 sqrt(ell) instead: the loop itself does not need L to decrease.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "verify/simulate.h"

namespace fbv::verify {

/// Which parameter the search varies.
enum class LimitParameter { kDelta, kEbar };

/// "delta" | "ebar".
std::string LimitParameterName(LimitParameter parameter);
/// Parses LimitParameterName's names; throws bounds::UsageError otherwise.
LimitParameter ParseLimitParameter(const std::string& name);

/// Options of FindEmpiricalLimit.
struct EmpiricalLimitOptions {
  LimitParameter parameter = LimitParameter::kDelta;
  /// The campaign at each value: method, controller (its delta is the fixed delta of an ebar
  /// search), ebar (fixed in a delta search), qbar, T, runs, seed, S, initial states, noise model,
  /// threads. worst_case_noise defaults to true here.
  SimulationOptions simulation;
  double s = 0.0;          ///< target radius; <= 0 means problem.defaults().s
  double settle_fraction = 0.25;  ///< the tail of [0, T] in which every sample must lie in B_s
  /// Start of the scan; <= 0: T/1000 (delta) or s/100 (ebar; an ebar search evaluates ebar = 0 first).
  double lo = 0.0;
  double hi = 0.0;         ///< end of the scan; <= 0: T/4 (delta) or s (ebar)
  double scan_factor = 1.5;  ///< geometric scan step
  /// Bisection stops when fail - pass <= rel_tol * max(pass, lo) (or after 60 halvings).
  double rel_tol = 1e-3;
  /// Stop a run as diverged once L exceeds this (speed); +inf keeps every run to T.
  double divergence_L = 1e12;
};

/// One evaluated value.
struct LimitEvaluation {
  double value = 0;
  int reached = 0, runs = 0, diverged = 0;
  double max_final_norm = 0;
  int first_failing_run = -1;
};

/// The empirical limit with its evidence.
struct EmpiricalLimit {
  LimitParameter parameter = LimitParameter::kDelta;
  double limit = 0;      ///< the largest value at which every run reached B_s (0 if even lo fails)
  double failing = 0;    ///< the smallest failing value found (+inf when none up to hi)
  bool bracketed = false;  ///< a failing value was found (else the limit is only >= hi)
  bool lo_fails = false;   ///< the runs fail already at lo (limit < lo, reported as 0)
  double fixed_delta = 0, fixed_ebar = 0, qbar = 0;  ///< the other parameters
  double S = 0, s = 0, T = 0;
  int runs = 0;
  std::uint64_t seed = 0;
  std::string noise;     ///< NoiseModelName
  std::string method;
  std::vector<LimitEvaluation> evaluations;  ///< in the order evaluated
  double seconds = 0;
};

/// Searches the limit (see the file comment). Throws bounds::UsageError for invalid options.
EmpiricalLimit FindEmpiricalLimit(const bounds::Problem& problem, const EmpiricalLimitOptions& options);

/// One value: simulates the campaign at `value` of the parameter and counts the runs in B_s.
LimitEvaluation EvaluateLimitPoint(const bounds::Problem& problem, const EmpiricalLimitOptions& options,
                                   double value);

/// What reports attach as `empirical: {delta_limit, ebar_limit, runs, seed, noise}` (JSON written
/// by the reports layer; a limit that was not searched is NaN and written as null; a bracketed =
/// false limit is a lower bound, written with `_is_lower_bound: true`).
struct EmpiricalSummary {
  double delta_limit = std::numeric_limits<double>::quiet_NaN();
  double ebar_limit = std::numeric_limits<double>::quiet_NaN();
  bool delta_is_lower_bound = false, ebar_is_lower_bound = false;
  int runs = 0;
  std::uint64_t seed = 0;
  std::string noise;
};

/// Merges one search into a summary (sets delta_limit or ebar_limit, runs, seed, noise).
void AddToSummary(const EmpiricalLimit& limit, EmpiricalSummary* summary);

/// certified / empirical: <= 1 for a sound certificate (a ratio above 1 means a simulated run left a
/// certified claim); NaN when either is not a positive finite number.
double ConservatismRatio(double certified, double empirical);

}  // namespace fbv::verify

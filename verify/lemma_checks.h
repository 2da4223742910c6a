#pragma once
/// @file
/// The decay inequalities of docs/theory.md section 4, checked on sampled states, each in two versions:
///  - "paper": the inequality as printed in the seed (or as its proofs use it);
///  - "provable": what docs/theory.md shows must hold; a violation means a bug or an unmet hypothesis.
/// Per inequality: the number of states evaluated, the violations (slack < -tol), the minimum
/// slack (rhs - lhs) and the worst witness state. States: uniform in the annulus
/// sstar < |x| <= Sstar, on spheres (radii 1.01 sstar, (sstar + S)/2, S, Sstar), and adversarial
/// states from a local random search that minimises each inequality's slack.
///
/// Configuration-level hypotheses (the parameter conditions of the method, (H3), (H4), wbar > 0,
/// ...) are evaluated once and reported in `hypotheses`; `hypotheses_met` is false when one fails.
/// Every row carries the hypotheses without which its inequality says nothing:
///  - the sampled annulus sstar < |x| <= Sstar is not empty;
///  - rows that use LipL, Lipf or Mtilde: these are finite and the constants ball is large enough
///    (Rc - Sstar >= EnlargementMargin, docs/theory.md 2.4 item 1);
///  - rows whose bound contains -wbar (every decay claim): wbar > 0 and finite (with wbar < 0 the
///    bound is positive and the inequality holds trivially);
///  - rows that are identities without noise (L3-P1 with q = 0, L3-P2 with e = 0): qbar > 0, ebar > 0.
/// Per-state preconditions (|x| > sstar, the state of DiA-2 for DiA-3, ...) decide whether a state
/// counts; states that fail them are counted in `skipped`. A state where either side is not
/// finite counts as a violation (`non_finite`): it never holds.
///
/// Each row ends in one status (CheckStatus): held, violated, or not checked (hypotheses unmet, or
/// no state was evaluated). Only provable rows that held or were violated say something about a
/// lemma; a row that was not checked is never counted as holding.
///
/// Sampling finds candidates; nothing here is a certificate (the constants may be sampled
/// estimates too, see verify/constants.h).

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "verify/constants.h"
#include "verify/controllers.h"

namespace fbv::verify {

/// The outcome of one row.
enum class CheckStatus {
  kHeld,        ///< hypotheses met, evaluated on >= 1 state, no violation
  kViolated,    ///< hypotheses met, some state violates it (or gave a non-finite value)
  kNotChecked,  ///< hypotheses unmet, or no state was evaluated: says nothing
};
/// "held", "violated", "not-checked" (the JSON spelling).
std::string ToString(CheckStatus status);

/// One inequality on the sampled states.
struct CheckResult {
  std::string name;        ///< the docs/theory.md section 4 row, e.g. "Thm 2 true flow"
  std::string version;     ///< "paper" or "provable"
  std::string inequality;  ///< the inequality in words
  int samples = 0;         ///< states (or formula evaluations) that counted
  int violations = 0;
  int skipped = 0;         ///< states whose per-state precondition failed
  double min_slack = std::numeric_limits<double>::infinity();
  Vec witness;             ///< the state of min_slack (empty for formula rows)
  int non_finite = 0;      ///< states where a side was NaN or infinite (counted as violations)
  bool hypotheses_met = true;
  std::string hypotheses;  ///< the configuration-level conditions and their values
  CheckStatus status = CheckStatus::kNotChecked;
  std::string status_reason;  ///< why not checked (the unmet conditions), or what was violated
};

/// Options of a lemma-check run.
struct LemmaCheckOptions {
  Method method = Method::kObc;
  ControllerParams controller;  ///< delta, r, alpha, solver path
  double ebar = 0.0;            ///< measurement error for the ME rows (drawn in the ball)
  double qbar = 0.0;            ///< disturbance for the SD rows (drawn in the ball)
  double chi = -1.0;            ///< Thm 2 chi; < 0 means the corrected bound delta wbar/(4 LipL (2 + delta Lipf))
  int samples = 1000;           ///< total states (a third each: annulus, spheres, adversarial)
  std::uint64_t seed = 1;
  double tol = 1e-9;            ///< violation when slack < -tol (1 + |lhs| + |rhs|)
  /// Optional: called before each sampled state is evaluated; it may throw to stop the checks
  /// (the Python module throws bounds::Cancelled on Ctrl-C). There is no report then.
  std::function<void()> poll;
};

/// All rows for the method.
struct LemmaCheckReport {
  std::vector<CheckResult> checks;
  LemmaConstants constants;
  double seconds = 0.0;
};

/// Counts of the rows by version and status.
struct LemmaCheckTally {
  int provable = 0, provable_held = 0, provable_violated = 0, provable_not_checked = 0;
  int provable_not_checked_with_violations = 0;  ///< informative only: hypotheses unmet
  int paper = 0, paper_held = 0, paper_violated = 0, paper_not_checked = 0;
  int paper_with_violations = 0;  ///< paper rows with a violation, whatever their status
  /// "name (version): reason" of the first provable row that was not checked (empty if none).
  std::string first_provable_not_checked;
};
LemmaCheckTally Tally(const LemmaCheckReport& report);

/// Runs every row of docs/theory.md section 4 that belongs to options.method (Lemma 1 for all).
LemmaCheckReport RunLemmaChecks(const bounds::Problem& problem, const LemmaConstants& constants,
                                const LemmaCheckOptions& options);

/// The seed's combined OBC disturbance bound (w/(delta LipL)) (delta/8 - (1 + delta Lipf)/16)
/// [Q section IV end]; negative in every example of docs/theory.md section 8 (erratum E12).
double SeedCombinedQbar(double wbar, double LipL, double Lipf, double delta);

/// Remark 1's delta-bar root (sqrt(a2^2 + 4 a1 a3) - a2) / (2 a1) with the choices of docs/theory.md 3.2
/// (c = wbar/2, M = Mtilde + c/(2 LipL), a1 = M^2 Lipf or M^2 LipL as printed), and Theorem 1's
/// lower bound 4 LipL r / wbar: P1 says root < lower bound always.
struct DiaFeasibility {
  double root = 0.0;
  double delta_min = 0.0;
};
DiaFeasibility DiaRemark1(const LemmaConstants& c, double r, bool printed_a1);

}  // namespace fbv::verify

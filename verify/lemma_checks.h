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
/// Per-state preconditions (|x| > sstar, the state of DiA-2 for DiA-3, ...) decide whether a state
/// counts; states that fail them are counted in `skipped`.
///
/// Sampling finds candidates; nothing here is a certificate (the constants may be sampled
/// estimates too, see verify/constants.h).

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "verify/constants.h"
#include "verify/controllers.h"

namespace fbv::verify {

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
  bool hypotheses_met = true;
  std::string hypotheses;  ///< the configuration-level conditions and their values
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
};

/// All rows for the method.
struct LemmaCheckReport {
  std::vector<CheckResult> checks;
  LemmaConstants constants;
  double seconds = 0.0;
};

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

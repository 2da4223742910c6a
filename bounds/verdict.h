#pragma once
/// @file
/// The three verdicts and the evidence behind them (style.md section 3).
///  - CERTIFIED: every finding closed by outward-rounded interval evaluation, on finite values;
///  - REFUTED: a counterexample point re-checked with interval arithmetic;
///  - INCONCLUSIVE: otherwise, with a reason code ("nan", "time-limit", "gap", "hypothesis-unmet:H3",
///    "dia-seed-infeasible", ...).
/// A failed *sufficient* condition is never a refutation: it gives INCONCLUSIVE.

#include <optional>
#include <string>
#include <vector>

#include "bounds/problem.h"

namespace fbv::bounds {

enum class Verdict { kCertified, kRefuted, kInconclusive };

/// "CERTIFIED", "REFUTED" or "INCONCLUSIVE".
std::string ToString(Verdict v);

/// One check of the construction.
struct Finding {
  std::string check;                       ///< name, e.g. "H3 stay-in" (docs/theory.md 3.1)
  Verdict verdict = Verdict::kInconclusive;
  Interval margin = Interval::empty();     ///< enclosure of bound - quantity; CERTIFIED needs lo >= 0
  std::optional<Vec> witness;              ///< REFUTED only: the re-checked point
  std::string reason = "not run";          ///< reason code when not CERTIFIED
  std::string detail;                      ///< the inequality in words, with its docs/theory.md reference
};

/// The combined verdict over findings.
struct Certificate {
  Verdict verdict = Verdict::kInconclusive;
  std::string reason = "not run";          ///< "" when CERTIFIED, else the first failing reason
  std::vector<Finding> findings;
};

/// Finding for lhs <= rhs: CERTIFIED when both are finite and lo(rhs - lhs) >= 0, else
/// INCONCLUSIVE with `reason` ("nan" when an end is not finite).
Finding CheckLessEq(const std::string& check, const Interval& lhs, const Interval& rhs,
                    const std::string& reason, const std::string& detail);

/// CERTIFIED only if every finding is (and there is at least one), REFUTED if any is, else
/// INCONCLUSIVE with the reason of the first inconclusive finding.
Certificate Combine(std::vector<Finding> findings);

}  // namespace fbv::bounds

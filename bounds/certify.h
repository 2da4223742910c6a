#pragma once
/// @file
/// The main job as a library function: validates the options, runs the construction asked for
/// (--construction; "best" runs every registered one, bounds/constructions/registry.h), collects
/// their results and picks the verdict; plus the search for the largest certified starting radius
/// (--find-S). The paper's construction and its defaults: bounds/constructions/paper/.

#include <optional>
#include <string>
#include <vector>

#include "bounds/certify_options.h"
#include "bounds/constructions/construction.h"
#include "bounds/constructions/paper/paper_construction.h"
#include "bounds/progress.h"
#include "bounds/quantities.h"
#include "bounds/table1.h"
#include "bounds/verdict.h"

namespace fbv::bounds {

/// Everything the main job computed: the paper's construction (its quantities, tables, findings;
/// filled when it ran, that is for --construction paper and best) and one entry per construction
/// run. `certificate` is the verdict of the construction asked for (for "best" the one
/// ChooseBest picks): the exit code of the main command.
struct CertifyResult : PaperResult {
  std::string construction = "best";  ///< CertifyOptions::construction (asked)
  /// One entry per construction run, in registry order (the paper's first when it ran).
  std::vector<ConstructionResult> certificates;
  /// Index into `certificates` of the one deciding `certificate` (-1: none ran).
  int chosen = -1;
  /// True when no search, sampling pass or A2 check of any construction was ended by the clock.
  bool reproducible() const;
  /// The deciding entry (nullptr when none ran).
  const ConstructionResult* Chosen() const;
};

/// Runs the main job. Throws std::invalid_argument for invalid options.
CertifyResult Certify(const Problem& p, const CertifyOptions& options);

/// One certification tried by FindS.
struct FindSTrial {
  double S = 0.0;
  Verdict verdict = Verdict::kInconclusive;
  std::string reason;
  double seconds = 0.0;
  double wbar_lower = 0.0;
  bool reproducible = true;  ///< CertifyResult::reproducible() of the trial
};

/// Result of the search for the largest certified S.
struct FindSResult {
  std::optional<double> S_max;            ///< largest S certified (nullopt: none)
  std::vector<FindSTrial> trials;
  std::optional<CertifyResult> at_S_max;  ///< the certification at S_max
  std::optional<CertifyResult> best_attempt;  ///< when none certified: the smallest S tried
  std::string reason;                     ///< why the search stopped / found nothing
  double seconds = 0.0;
};

/// Bisection on certified verdicts for the largest S in (s, S0], S0 = options.S or the problem's
/// S (grown by 1.5x while certified, at most 4 times). Each trial gets an equal share of
/// `budget_seconds`; stops after `max_trials` trials or when the bracket is within 1 %.
/// budget_seconds = infinity (with options.max_boxes): every trial runs without a clock, and
/// the search ends on max_trials and the bracket alone (deterministic).
FindSResult FindS(const Problem& p, const CertifyOptions& options, double budget_seconds,
                  int max_trials = 10);

}  // namespace fbv::bounds

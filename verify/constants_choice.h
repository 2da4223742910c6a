#pragma once
/// @file
/// How `verify` chooses the constants of its lemma checks (the --constants option), as a library
/// function shared by the CLI and the Python module. Certified and sampled constants live on the
/// main job's balls B_S, B_Sstar, B_Rc (bounds::MainJobQuantityOptions), so that `verify` and the
/// main job speak of the same sets; whether a ball is large enough is a hypothesis of the rows.
///  - "theory": docs/theory.md section 8 (E1-E5 at S = 1, s = 0.4 only), on the smallest ball of
///    the fixed point (TheoryExampleConstantsAtFixedPoint);
///  - "certified": the main job's certified quantities (CertifiedLemmaConstants);
///  - "sampled": EstimateConstants (flagged not certified);
///  - "auto": theory when the radii are theirs, else certified, else sampled (the reason the
///    certified ones were unavailable is kept in LemmaConstants::certified_unavailable).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bounds/problem.h"
#include "bounds/progress.h"
#include "verify/constants.h"
#include "verify/controllers.h"

namespace fbv::verify {

/// What the constants are for. Unset radii and margin take the main job's defaults.
struct ConstantsRequest {
  std::string mode = "auto";          ///< auto | theory | certified | sampled
  Method method = Method::kObc;       ///< enters the fixed point of the constants ball
  std::optional<double> S, s;         ///< radii (default: the problem's)
  std::optional<double> margin;       ///< Rc = Sstar + margin (default: the main job's ehat + qhat)
  double ebar = 0.0, qbar = 0.0;
  ControllerParams controller;        ///< delta, r, alpha enter the margin rho_m
  std::uint64_t seed = 1;             ///< seed of the sampled estimates
  double budget_seconds = 10.0;       ///< budget of the certified quantities
  bounds::Progress* progress = nullptr;  ///< not owned; may cancel (bounds::Cancelled)
  bool parallel = true;               ///< certified quantities on all cores (false: one core)
  /// A-priori bounds of the main job (default s/8), e.g. a problem file's defaults.ehat/qhat.
  std::optional<bounds::Interval> ehat, qhat;
};

/// The constants chosen, and what happened on the way.
struct ChosenConstants {
  LemmaConstants constants;
  std::vector<std::string> notes;  ///< e.g. "certified constants unavailable (...); using sampled estimates"
};

/// Chooses the constants as the file comment says. Throws bounds::UsageError for an unknown
/// mode, for s >= S, for "theory" where docs/theory.md section 8 has no values for these radii,
/// and for "certified" when a quantity cannot be enclosed (naming it and why);
/// bounds::Cancelled passes through.
ChosenConstants ChooseLemmaConstants(const bounds::Problem& problem, const ConstantsRequest& request);

}  // namespace fbv::verify

#pragma once
/// @file
/// How `verify` chooses the constants of its lemma checks (the --constants option), as a library
/// function shared by the CLI and the Python module:
///  - "theory": docs/theory.md section 8 (E1-E5 only; the enlarged ball Rc iterated three times);
///  - "certified": bounds::ComputeQuantities (certified enclosures, rigorous sides; Lhatstar_e
///    sampled), with the margin rho_m of sampled estimates;
///  - "sampled": EstimateConstants (flagged not certified);
///  - "auto": theory, else certified, else sampled.

#include <cstdint>
#include <string>
#include <vector>

#include "bounds/problem.h"
#include "bounds/progress.h"
#include "verify/constants.h"
#include "verify/controllers.h"

namespace fbv::verify {

/// What the constants are for.
struct ConstantsRequest {
  std::string mode = "auto";    ///< auto | theory | certified | sampled
  double S = 0.0, s = 0.0;      ///< radii (ehat = qhat = s/8)
  double ebar = 0.0, qbar = 0.0;
  ControllerParams controller;  ///< delta, r, alpha enter the margin rho_m
  std::uint64_t seed = 1;       ///< seed of the sampled estimates
  double budget_seconds = 10.0; ///< budget of the certified quantities
  bounds::Progress* progress = nullptr;  ///< not owned; may cancel (bounds::Cancelled)
};

/// The constants chosen, and what happened on the way.
struct ChosenConstants {
  LemmaConstants constants;
  std::vector<std::string> notes;  ///< e.g. "certified constants unavailable; using sampled estimates"
};

/// Chooses the constants as the file comment says. Throws bounds::UsageError for an unknown
/// mode, for "theory" on a problem without docs/theory.md section 8 values, and for "certified"
/// when a quantity cannot be enclosed within the budget; bounds::Cancelled passes through.
ChosenConstants ChooseLemmaConstants(const bounds::Problem& problem, const ConstantsRequest& request);

}  // namespace fbv::verify

#pragma once
/// @file
/// The options of the main job (bounds/certify.h), shared by every construction
/// (bounds/constructions/construction.h): the same inputs for the paper's construction and for the
/// sharper ones beside it.

#include <optional>
#include <string>

#include "bounds/interval.h"

namespace fbv::bounds {

class Progress;

/// Options of the main job. Unset parameters take the defaults of the file comment.
struct CertifyOptions {
  std::string method = "obc";  ///< obc | dia | infc
  std::optional<Interval> S, s, ehat, qhat, delta, r, alpha;
  std::optional<double> margin;   ///< Rc = Sstar + margin (default ehat + qhat)
  double tol = 1e-3;              ///< relative tolerance of the searches
  /// Wall-clock budget of one certification; infinity (only with max_boxes): the clock is not
  /// consulted and the result is the same on every machine and with 1 or many threads.
  double budget_seconds = 8.0;
  /// Deterministic budget: the boxes of each branch and bound (every quantity search and A2).
  /// Unset: the defaults of QuantityOptions (4e6) and BnbOptions (2e6). Boxes first, seconds
  /// second: a search stops on whichever budget it reaches first, and says which (stopped_by).
  std::optional<long> max_boxes;
  bool parallel = true;
  /// See QuantityOptions::stop_at_counterexample (FindS sets it for its trials).
  bool stop_at_counterexample = false;
  /// Optional progress reporter (not owned, bounds/progress.h): every branch and bound is a phase
  /// named after its quantity; FindS sets the context "find-S step k/K, S = ..., last VERDICT".
  Progress* progress = nullptr;
  /// Which construction decides the verdict (bounds/constructions/registry.h): "paper",
  /// "sublevel", "local", or "best" (every registered construction that applies to the method
  /// runs; see ChooseBest). Default "paper": the local construction has no wall-clock budget of its
  /// own yet (on ENDI it runs for minutes), so "best" is opt-in until it has one.
  std::string construction = "paper";
  /// Admissible-bound searches of the sharper constructions (docs/theory.md 10.3, "Admissible
  /// bounds"): when set, a construction may search for the largest certified delta (ebar, qbar
  /// fixed) instead of certifying the given delta only. Off by default (one certification).
  bool search_delta = false;
  /// The local construction (docs/theory.md 10.3) writes its certified input table (JSON, the
  /// controller its claim covers) to this file when set and the table is complete.
  std::string controller_out;
  /// A message for invalid options (unknown method, non-positive radii), nullopt when valid.
  std::optional<std::string> Validate() const;
};

}  // namespace fbv::bounds

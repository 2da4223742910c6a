#pragma once
/// @file
/// A construction turns the same inputs (a Problem, the CertifyOptions) into a claim of practical
/// stability of the sampled-data loop of docs/theory.md section 1 and its verdict. The paper's
/// construction (docs/theory.md sections 2-3) is one; the sublevel-band construction (10.2) and the
/// local sampled-data certificate (10.3) stand beside it. Each lives in a folder of its own under
/// bounds/constructions/ and is listed once in bounds/constructions/registry.cc; the pipeline
/// (bounds/certify.cc), the JSON (`certificates`) and the reports read only this interface.
///
/// What a CERTIFIED result claims: every trajectory of the loop run by `controller` (with the
/// method's input rule), sampling period `delta`, measurement errors |e_k| <= ebar and disturbances
/// |q(t)| <= qbar, started in B_S (region.S), stays bounded and enters B_s (region.s) for good.
/// `delta`, `ebar`, `qbar` are certified values: their lower ends are admissible.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bounds/certify_options.h"
#include "bounds/method.h"
#include "bounds/quantities.h"
#include "bounds/verdict.h"

namespace fbv::bounds {

/// The sets a claim is about: start ball B_S, target ball B_s, and for sublevel constructions the
/// start level c (B_S inside {L <= c}) and the target level ell ({L <= ell + overshoot} inside B_s).
struct ClaimRegion {
  Interval S = Interval::empty(), s = Interval::empty();
  std::optional<Interval> c, ell;
};

/// A counterexample of a construction: the re-checked state, its L value, and whether it lies in
/// the region on which the construction needs decay (for the paper: the annulus; for sublevel
/// constructions: the band). A state outside {L <= c} refutes only the ball construction, never the
/// CLF: `in_band` says which at a glance.
struct Counterexample {
  DecayViolation violation;
  /// True when the state is certainly in the band ell' <= L <= c' of the sublevel constructions;
  /// nullopt when no band was defined (the paper's construction before its band is known).
  std::optional<bool> in_band;
  /// What the counterexample refutes, in words ("every controller for this delta", "the paper's
  /// decay hypothesis on the annulus", ...).
  std::string refutes;
};

/// How a construction's searches ended (boxes first, seconds second).
struct BudgetUsed {
  long boxes = 0;
  BudgetStop stopped_by = BudgetStop::kNotRun;
  bool reproducible = true;  ///< no search or sampling pass was ended by the clock
};

/// The result of one construction (one entry of the JSON `certificates` array).
struct ConstructionResult {
  std::string construction;       ///< id(): "paper", "sublevel", "local"
  /// Construction::title() (filled by the orchestrator when the construction leaves it empty).
  std::string title;
  Method method = Method::kObc;
  Certificate certificate;        ///< verdict, reason code, findings (the one deciding first)
  ClaimRegion region;
  Interval delta = Interval::empty(), ebar = Interval::empty(), qbar = Interval::empty();
  /// Which controller the claim covers, precisely (for example "OBC, any input within 1e-9 of the
  /// predicted minimum" or "the certified input table certified_inputs.json").
  std::string controller;
  std::optional<Counterexample> counterexample;
  /// Quantities of this construction (band constants, decrement gamma, ...), same form as the
  /// paper's quantities so that JSON and reports print them with one code path.
  std::vector<Quantity> quantities;
  BudgetUsed budget;
  double seconds = 0.0;
};

/// Facts computed once and shared by the constructions of one run (each may be absent).
struct Evidence {
  /// The paper's quantities when the paper's construction ran first (Lhat, lhat, ...).
  const Quantities* paper = nullptr;
};

/// One construction. Implementations are stateless and thread-safe.
class Construction {
 public:
  virtual ~Construction() = default;
  /// "paper", "sublevel", "local": the value of --construction and of JSON `construction`.
  virtual std::string id() const = 0;
  /// One line for reports ("Sublevel band with continuous-time decay (docs/theory.md 10.2)").
  virtual std::string title() const = 0;
  /// A message when the construction cannot run with these options (nullopt: it can).
  virtual std::optional<std::string> Validate(const CertifyOptions& options) const {
    (void)options;
    return std::nullopt;
  }
  /// Runs the construction. Never throws for mathematical failures (they are INCONCLUSIVE with a
  /// reason); throws std::invalid_argument for invalid options.
  virtual ConstructionResult Run(const Problem& p, const CertifyOptions& options,
                                 const Evidence& evidence) const = 0;
};

}  // namespace fbv::bounds

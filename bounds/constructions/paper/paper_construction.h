#pragma once
/// @file
/// The paper's construction (docs/theory.md sections 2-3): quantities on the balls B_S, B_Sstar,
/// B_Rc, Table 1 per method (3.5), the implicit side conditions (2.4) and, for OBC, Assumption 2
/// checked directly ("A2 finite step"). The reference row of every run (registry order: first).
///
/// Defaults [C]: S, s, delta, r, alpha from the problem (bounds::ProblemDefaults); ehat = qhat = s/8
/// (docs/theory.md 2.1). When delta is not given, the certificate uses the largest delta admitted by
/// the method's delta conditions (rounded down), capped by the problem's delta: the existence form
/// of practical stability (Definition 1: "there exist ebar, qbar, delta"). The certified
/// disturbance pair is the method's provable pair capped by the a-priori bounds (ehat, qhat).
///
/// OBC: Theorem 2's nominal decay L(x + delta f(x, kappa(x))) - L(x) <= -delta wbar / 2 needs
/// Assumption 2 (E8c). It is checked directly ("A2 finite step"): on every box X of the annulus an
/// input u_X is chosen and L(x + delta f(x, u_X)) - L(x) <= delta max_g <g, f(X, u_X)> with g over
/// the gradients of the pieces that can be active on hull(X, X + delta f(X, u_X)) (mean-value
/// theorem on a piece active at x, whose value bounds L from above).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bounds/certify_options.h"
#include "bounds/constructions/construction.h"
#include "bounds/method.h"
#include "bounds/quantities.h"
#include "bounds/table1.h"
#include "bounds/verdict.h"

namespace fbv::bounds {

/// Everything the paper's construction computed (the paper-specific part of CertifyResult).
struct PaperResult {
  Method method = Method::kObc;
  std::string problem_name, problem_description;
  int n = 0, m = 0;
  std::vector<Interval> U;
  Interval S{0.0}, s{0.0}, ehat{0.0}, qhat{0.0}, delta{0.0}, r{0.0}, alpha{0.0};
  std::string delta_source;       ///< "user", "problem default" or "largest admissible"
  Quantities quantities;
  std::vector<MethodTable> tables;       ///< obc, dia, infc (in that order)
  std::optional<Quantity> euler_decay;   ///< OBC: the A2 finite-step check (inf of the rate bound)
  Certificate certificate;
  std::optional<DecayViolation> counterexample;
  Interval ebar = Interval::empty(), qbar = Interval::empty();  ///< the certified pair (lower ends)
  double seconds = 0.0;
  std::vector<std::pair<std::string, double>> phase_seconds;
  std::optional<long> max_boxes;  ///< CertifyOptions::max_boxes
  double budget_seconds = 0.0;    ///< CertifyOptions::budget_seconds (infinity: no clock)
  /// True when no search, sampling pass or A2 check was ended by the clock (the numbers then
  /// depend only on the options, not on the machine or the threads).
  bool reproducible() const;
  /// The table of the selected method.
  const MethodTable& table() const;
};

/// The options of the main job's quantity searches (radii and a-priori bounds with their defaults,
/// margin of the constants ball, tolerance, budget share). The paper's construction uses them;
/// `verify` uses them too, so that its certified constants live on the same balls B_S, B_Sstar,
/// B_Rc. Throws std::invalid_argument when s >= S.
QuantityOptions MainJobQuantityOptions(const Problem& p, const CertifyOptions& options);

/// The paper's construction, registered as "paper".
class PaperConstruction final : public Construction {
 public:
  std::string id() const override { return "paper"; }
  std::string title() const override {
    return "The paper's construction: decay on the annulus up to Rc, Table 1 (docs/theory.md 2-3)";
  }
  ConstructionResult Run(const Problem& p, const CertifyOptions& options,
                         const Evidence& evidence) const override;
  /// The full result (quantities, tables, findings); Run returns its Summary. Options must be
  /// valid (CertifyOptions::Validate); throws std::invalid_argument when s >= S.
  PaperResult RunDetailed(const Problem& p, const CertifyOptions& options) const;
  /// The entry of the `certificates` list for a paper result.
  static ConstructionResult Summary(const PaperResult& r);
  /// The registered instance.
  static const PaperConstruction& Instance();
};

}  // namespace fbv::bounds

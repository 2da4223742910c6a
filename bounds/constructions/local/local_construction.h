#pragma once
/// @file
/// The local sampled-data certificate (construction id "local", docs/theory.md 10.3 and 10.6):
/// (S1)-(S5) of docs/theory.md 10.1 checked directly for one sampling period, cell by cell, with
/// the flow enclosure of bounds/flow/flow_enclosure.h instead of global constants.
///
/// The certified controller is **the certified input table** (InputTable): boxes X_j of
/// measurement space with one input u_j each, kappa(xhat) := u_j for the first cell (in table
/// order) whose closed box contains xhat. The check of cell j covers every state
/// x in (X_j + [-ebar, ebar]^n) inside the domain box D with L(x) <= c, so any cell containing
/// xhat = x + e may be the one used. The inputs are candidates (a double minimisation of
/// L(Phi_delta(xhat_j, u)) over U at the cell centre, "OBC at the centre"); only the interval
/// checks certify.
///
/// Per cell and candidate input, over sub-boxes Y of the cell's states (bisected when needed):
///  - (S2) if Y may meet the band ell <= L <= c: the decrement L(x(delta)) - L(x) <= max over the
///    Clarke-gradient boxes g of L over hull(Y, endpoint) of sup <g, displacement> (Lebourg's
///    mean-value theorem; for min-type L the gradient boxes cover every lambda that can be active,
///    which is Danskin's bound) must be < 0; gamma is the least margin;
///  - (S3) if Y may meet {L <= ell}: sup L(x(delta)) is recorded (Delta = max - ell);
///  - (S4) the inter-sample overshoot sup_t L(x(t)) - L(x) <= max_g sup <g, excursion> (g over the
///    a-priori box) is recorded (Delta_t), and sup_t L(x(t)) for the target check (S5).
/// A cell whose candidates all fail is bisected; one that fails at the minimum width ends the run
/// INCONCLUSIVE, unless a state of it is certainly in the band and every input of U (enclosed
/// over sub-boxes of U, e = q = 0) gives L(x(delta)) - L(x) >= 0: REFUTED (no controller
/// satisfies (S2) there for this delta). Cells are checked in rounds, in parallel (oneTBB), each
/// into its own slot: results are the same bit for bit with any number of threads.

#include <optional>
#include <string>
#include <vector>

#include "bounds/constructions/construction.h"
#include "bounds/flow/flow_enclosure.h"

namespace fbv::bounds::local {

/// One cell of the certified input table.
struct TableCell {
  IVec box;  ///< measurement box (closed)
  Vec u;     ///< the input held when the measurement lies in the box
};

/// The certified input table (the controller a "local" certificate covers).
struct InputTable {
  std::string problem;
  int n = 0, m = 0;
  double delta = 0.0, ebar = 0.0, qbar = 0.0;
  std::vector<TableCell> cells;
  /// The input of the first cell whose closed box contains xhat; nullopt outside every cell.
  std::optional<Vec> Lookup(const Vec& xhat) const;
  /// JSON: {"format": "fbv-input-table", "version": 1, "problem", "n", "m", "delta", "ebar",
  /// "qbar", "cells": [{"box": [[lo, hi], ...], "u": [...]}, ...]} (17 significant digits).
  std::string ToJson() const;
};

/// Options of CertifyLocal (CertifyOptions is mapped onto these by LocalConstruction::Run).
struct LocalOptions {
  Interval S{1.0}, s{0.4}, ebar{0.0}, qbar{0.0}, delta{0.1};
  /// Start level; nullopt: the upper end of the enclosure of sup_{B_S} L. When set, (S1) is
  /// checked against it (and skipped when `check_S` is false: a claim from Omega_c).
  std::optional<double> c;
  bool check_S = true;
  /// Target level ell as a fraction of the certified lower bound of
  /// ell_s = inf {L(x) : x in D, |x| >= s}; tried in order until (S5) holds.
  std::vector<double> ell_fractions = {0.5, 0.25};
  /// (S4)/domain: D = [-R, R]^n with inf over the boundary of L >= (1 + domain_margin) c proven.
  double domain_margin = 0.5;
  /// Smallest cell width (absolute, [x]); 0: max(width(D) / 2^9, ebar / 4).
  double min_cell_width = 0.0;
  /// Budget: total cell checks (deterministic).
  long max_cells = 400000;
  /// State sub-boxes per cell and candidate.
  int max_state_boxes = 64;
  /// Candidate inputs tried per cell (best predicted first).
  int candidates = 3;
  /// Sub-boxes of U for the refutation check.
  int refute_boxes = 4096;
  bool parallel = true;
  /// Flow enclosure options; at least 4 pieces, so that the inter-sample overshoot is bounded
  /// piece by piece.
  flow::FlowOptions flow = [] {
    flow::FlowOptions f;
    f.substeps = 4;
    return f;
  }();
};

/// The result with the table and the constants of the certificate.
struct LocalResult {
  ConstructionResult result;
  InputTable table;
  double c = 0.0, ell = 0.0, ell_s = 0.0;
  double gamma = 0.0;       ///< least certified decrement on the band
  double Delta = 0.0;       ///< core overshoot at samples
  double Delta_t = 0.0;     ///< inter-sample overshoot
  double target_sup = 0.0;  ///< sup of L between samples from Omega_{ell + Delta}
  double R = 0.0;           ///< domain half-width
  long cells_checked = 0;
  long state_boxes = 0;
  /// First failing cell (INCONCLUSIVE / REFUTED), with its level range.
  std::optional<IVec> failing_cell;
  std::optional<Interval> failing_L;
};

/// Runs the local certificate (never throws for mathematical failures).
LocalResult CertifyLocal(const Problem& p, const LocalOptions& options);

/// Largest certified delta in [lo, hi] by bisection on certified verdicts (ebar, qbar fixed), with
/// `steps` bisections; the result of the largest certified delta (nullopt: none certified).
std::optional<LocalResult> LargestCertifiedDelta(const Problem& p, LocalOptions options, double lo,
                                                 double hi, int steps);
/// Largest certified ebar in [0, hi] for the options' delta and qbar (likewise).
std::optional<LocalResult> LargestCertifiedEbar(const Problem& p, LocalOptions options, double hi,
                                                int steps);
/// Largest certified qbar in [0, hi] for the options' delta and ebar (likewise).
std::optional<LocalResult> LargestCertifiedQbar(const Problem& p, LocalOptions options, double hi,
                                                int steps);

/// The construction of the registry.
class LocalConstruction : public Construction {
 public:
  std::string id() const override { return "local"; }
  std::string title() const override {
    return "Local sampled-data certificate: certified input table (docs/theory.md 10.3)";
  }
  std::optional<std::string> Validate(const CertifyOptions& options) const override;
  ConstructionResult Run(const Problem& p, const CertifyOptions& options,
                         const Evidence& evidence) const override;
  /// Maps the shared options onto LocalOptions (ebar = ehat, qbar = qhat, problem defaults).
  static LocalOptions FromCertifyOptions(const Problem& p, const CertifyOptions& options);
};

}  // namespace fbv::bounds::local

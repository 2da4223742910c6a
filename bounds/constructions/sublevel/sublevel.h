#pragma once
/// @file
/// The sublevel-band construction (docs/theory.md 10.4, the checkable form of 10.1 + 10.2): start
/// set B_S inside Omega_c = {L <= c}, target Omega_ell, decay required only on the band
/// B+ = {ell - LipL ebar <= L <= c + LipL ebar} (the states the controller is evaluated at), and
/// the constants LipL, Lipf, Mtilde taken on K = Omega_{c+m} intersected with B_R (a proven shell
/// L > c + m on R <= |x| <= R + h keeps every trajectory from B_S inside B_R), never on B_Sstar.
///
/// Method: OBC only (Theorem-2-type estimate of docs/theory.md 3.3, provable column, with the
/// finite-step Euler rate checked directly on the band). DiA has no certificate (P1) and InfC's
/// band version is not implemented: both give INCONCLUSIVE with the reason.
///
/// Every inequality of docs/theory.md 10.4 is a Finding; CERTIFIED only when all are closed by
/// outward-rounded enclosures with finite ends. A state of the band without a decay direction
/// (re-checked over all of U) is REFUTED with its L value and in_band = true.

#include <optional>
#include <string>
#include <vector>

#include "bounds/constructions/construction.h"

namespace fbv::bounds {

/// The delta-independent part of the construction (docs/theory.md 10.4, "Data").
struct SublevelSetup {
  bool ok = false;
  std::string reason;           ///< why not ok ("shell-not-proven", "nan:LipL", ...)
  Interval S{0.0}, s{0.0};
  Quantity Lhat, R, LipL, Lipf, Mtilde, ells;
  double c = 0.0;               ///< start level (upper end of Lhat)
  double m = 0.0;               ///< level margin: K = Omega_{c + m} (inside B_R)
  double cplus = 0.0;           ///< c + m, rounded up
  double shell = 0.0;           ///< width h of the proven shell R <= |x| <= R + h
  long boxes = 0;
  BudgetStop stopped_by = BudgetStop::kNotRun;
};

/// One check of the conditions (C1)-(C7) of docs/theory.md 10.4 at (delta, ebar, qbar).
struct SublevelTrial {
  Interval delta{0.0}, ebar{0.0}, qbar{0.0};
  bool certified = false;
  std::string reason;           ///< first failing condition ("" when certified)
  double ell = 0.0;             ///< target level chosen (largest with (C6), (C7))
  double ell_minus = 0.0;       ///< lower edge of the decay band, ell - LipL ebar (rounded down)
  double band_hi = 0.0;         ///< upper edge of the decay band, c + LipL ebar (rounded up)
  Interval rho{0.0};            ///< ebar + delta (Mtilde + qbar)
  Interval ell1 = Interval::empty(), ell2 = Interval::empty();  ///< Reach(ell), Reach(ell1)
  Quantity rate;                ///< rho_B: inf over the band of the Euler rate (lower end rigorous)
  Interval err = Interval::empty();    ///< the error terms of (C5)
  Interval gamma = Interval::empty();  ///< decrement per step, delta rho_B - err - eps_opt
  std::vector<Finding> findings;
  long boxes = 0;
  BudgetStop stopped_by = BudgetStop::kNotRun;
};

/// A certified point of the delta-versus-noise trade-off (every point is a certified claim).
struct TradeoffPoint {
  Interval delta{0.0}, ebar{0.0}, qbar{0.0};
};

/// Tolerance of OBC's minimisation covered by the claim: any input whose Euler prediction
/// L(xhat + delta f(xhat, u)) is within this of the minimum over U ([L], absolute).
inline constexpr double kSublevelOptTolerance = 1e-9;

/// The computations of the sublevel construction, exposed for tests and benchmarks.
class SublevelEngine {
 public:
  /// Uses S, s, ehat, qhat, tol, max_boxes, budget_seconds, parallel of `options` (defaults of
  /// MainJobQuantityOptions). `margin_fraction`: m = margin_fraction * c.
  SublevelEngine(const Problem& p, const CertifyOptions& options, double margin_fraction = 0.5);
  /// Lhat, the shell, the constants on K and ell_s. Idempotent.
  const SublevelSetup& Setup();
  /// Checks (C1)-(C7) at (delta, ebar, qbar). @pre Setup().ok
  SublevelTrial Trial(const Interval& delta, const Interval& ebar, const Interval& qbar);
  /// Largest certified delta at (ebar, qbar) (coarse geometric grid below the closed-form cap of
  /// (C3), then bisection); nullopt when none. `cap`: delta never above it.
  std::optional<SublevelTrial> LargestDelta(const Interval& ebar, const Interval& qbar, double cap);
  /// Largest certified t in [0, 1] with (t ebar, t qbar) at delta (t = 1, 0, then 1/4, 1/16, ...,
  /// 4^-6 down to the first certified, then `steps` bisections); nullopt when t = 0 fails.
  std::optional<SublevelTrial> LargestNoise(const Interval& delta, const Interval& ebar, const Interval& qbar,
                                            int steps = 8);
  /// Searches the decay band {lo <= L <= hi} (inside B_R) for a state without a decay direction.
  std::optional<Counterexample> FindDecayViolation(double lo, double hi);
  /// Reach(a): sup of L(z) over |z - x| <= delta (M_x + qbar), x in Omega_a cut with B_R, M_x the
  /// sup of |f| over B_rho(x) x U (upper end rigorous). @pre a <= c and (C3) for rho.
  Interval Reach(double a, const Interval& delta, const Interval& qbar, double rho);
  const Problem& problem() const { return p_; }
  double ehat() const { return ehat_; }
  double qhat() const { return qhat_; }
  long boxes() const { return boxes_; }
  BudgetStop stopped_by() const { return stopped_by_; }

 private:
  BnbOptions Bnb(const std::string& label) const;
  void Account(const BnbResult& r);
  Region KRegion(double level, bool with_inputs) const;
  const Problem& p_;
  CertifyOptions o_;
  double margin_fraction_;
  double ehat_ = 0.0, qhat_ = 0.0;
  double deadline_ = 0.0;
  SublevelSetup setup_;
  bool setup_done_ = false;
  long boxes_ = 0;
  BudgetStop stopped_by_ = BudgetStop::kNotRun;
};

/// The Construction "sublevel" (registered in bounds/constructions/registry.cc).
class SublevelConstruction : public Construction {
 public:
  std::string id() const override { return "sublevel"; }
  std::string title() const override {
    return "Sublevel band with constants on the sublevel set (docs/theory.md 10.4)";
  }
  ConstructionResult Run(const Problem& p, const CertifyOptions& options, const Evidence& evidence) const override;
  /// Run plus the certified trade-off points (also listed in ConstructionResult::quantities).
  ConstructionResult RunWithTradeoff(const Problem& p, const CertifyOptions& options,
                                     std::vector<TradeoffPoint>* tradeoff) const;
};

/// The registered instance.
const Construction& SublevelConstructionInstance();

}  // namespace fbv::bounds

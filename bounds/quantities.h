#pragma once
/// @file
/// The quantities of the paper's construction (docs/theory.md 2.2) with the tight comparison functions
/// of docs/theory.md 2.3, each as a rigorous enclosure computed by branch and bound on a bounds::Problem.
///
/// Geometry, constants ball and choices [C] (documented in the report):
///  - Lhat = sup_{|x| <= S} L                                  rigorous side: upper
///  - Sstar = sup{|x| : L(x) <= Lhat} (docs/theory.md 2.3.1). Upper end R: proven
///    inf L > Lhat.hi on all of |x| >= R, in three parts: the shell R <= |x| <= R + shell
///    (shell := margin, below; R found by bisection), the annulus R + shell <= |x| <= 64 max(S, Sstar_lo)
///    (branch and bound) and the exterior beyond it (SublevelSetMissesExterior). A point of
///    {L <= Lhat.hi} found beyond R restarts the search from its norm; when a part is neither proven
///    nor refuted, Sstar is not enclosed (INCONCLUSIVE, `problems` says which part and why).
///    Lower end: max of S (B_S lies in {L <= Lhat}), SstarLowerBound and the norms of points z with
///    L(z) <= Lhat.lo (Lhat.lo is attained in B_S), so it is a proof too (S* >= lower end).
///    The shell also gives the step argument: sampled states move by at most delta (Mtilde + qbar)
///    per step, which (H4) keeps below the shell width, so samples in {L <= Lhat} stay in B_Sstar.  upper
///  - Lhatstar = sup_{|x| <= Sstar.hi} L                       upper
///  - constants ball B_Rc, Rc := Sstar.hi + margin (margin default ehat + qhat, docs/theory.md 2.4
///    item 1; the fixed-point condition rho_m >= max{delta (Mtilde + qbar), ebar, r, ...} is
///    checked by the caller: (H4) and ebar <= ehat already bound the OBC terms by ehat + qhat)
///  - LipL = sup_{B_Rc} max over pieces that can be active of |grad_x G| (Clarke bound, 2.3) upper
///  - Lipf = sup_{B_Rc x U} of the spectral norm of df/dx (min of Frobenius, Gershgorin on J^T J
///    and Collatz-Wielandt on |J|^T |J|)                        upper
///  - Mtilde = sup_{B_Rc x U} |f(x, u)|                        upper
///  - shat = s - ehat - qhat (interval)                         lower (must be > 0, E10)
///  - lhat = inf_{shat.lo <= |x| <= Rc} L  (alpha1(shat), restricted to the constants ball) lower
///  - sstar = the largest rho found with sup_{|x| <= rho} L < lhat.lo / 4            lower
///  - wbar = inf_{sstar.lo/2 <= |x| <= Rc} w(x), w(x) = -min_{u in U} D_{f(x,u)} L(x) (E1).
///    On a box X, w >= -hi EncloseDini(X, {u_X}) for inputs u_X chosen at the box centre (bang-bang
///    along the active gradients for control-affine problems, the best vertex or centre of U
///    otherwise), and w <= -lo EncloseDini(X, U). A point c of the annulus with
///    lo EncloseDini({c}, U) > 0 has no decay direction: a counterexample.   lower

#include <optional>
#include <string>
#include <vector>

#include "bounds/branch_and_bound.h"
#include "bounds/problem.h"

namespace fbv::bounds {

/// Which end of an enclosure a certificate may use.
enum class RigorousSide { kUpper, kLower, kBoth };
std::string ToString(RigorousSide side);

/// One quantity: an enclosure of its exact value, the side that is rigorous, a witness.
struct Quantity {
  std::string name;
  Interval enclosure = Interval::empty();
  RigorousSide side = RigorousSide::kUpper;
  std::optional<Vec> witness;
  long boxes = 0;
  double seconds = 0.0;
  std::string stop = "not run";  ///< stop reason of the last search ("converged", "time-limit", ...)
  /// Which budget ended the searches of this quantity, over all of them and the phase's own loop
  /// (the Sstar and sstar bisections): seconds if the clock cut any short, else boxes if a box
  /// budget did, else converged.
  BudgetStop stopped_by = BudgetStop::kNotRun;
  std::string note;              ///< method of computation, limitations
  /// True for a quantity that no certificate of this run uses (reported for reference): Sstar
  /// when it is not enclosed and the certificate stands on Sreach instead, Sreach when Sstar is
  /// enclosed. An informational quantity that is not ok() never makes a verdict INCONCLUSIVE.
  bool informational = false;
  /// True when both ends are finite (an empty / NaN / unbounded enclosure never certifies).
  bool ok() const { return IsFinite(enclosure); }
  /// The rigorous end (upper or lower); NaN when not ok().
  double rigorous() const;
};

/// A state where no input decreases L: lo of the enclosure of min_u D_{f(x,u)} L(x) over all U
/// is >= 0 (re-checked by interval evaluation at the point). Then w(x) <= 0, so wbar <= 0 and
/// no certificate (which needs wbar > 0) exists; f = 0 for every u (D = 0) is such a state.
struct DecayViolation {
  Vec x;
  Interval min_dini;   ///< enclosure of {D_{f(x,u)} L(x) : u in U}; lower end >= 0
  Interval L;          ///< enclosure of L(x)
  double norm = 0.0;
  /// Why x lies in the decay annulus sstar/2 <= |x| <= Rc of every valid certificate.
  std::string why_in_annulus;
};

/// Inputs of ComputeQuantities.
struct QuantityOptions {
  Interval S{1.0};
  Interval s{0.4};
  Interval ehat{0.05};
  Interval qhat{0.05};
  /// Rc = Sstar.hi + margin; nullopt means margin = ehat + qhat. 0 reproduces the seed's B_Sstar
  /// (the Sstar shell then keeps the width ehat + qhat).
  std::optional<double> margin;
  double tol = 1e-3;             ///< relative tolerance of every search
  /// Total wall-clock budget, split over the phases. Infinity: none, so that every search and
  /// sampling pass ends on its own counts (max_boxes, its sample count, its tolerance) and the
  /// result is the same on every machine and with any number of threads (the deterministic budget).
  double budget_seconds = 10.0;
  long max_boxes = 4000000;      ///< box budget of each branch and bound (one per search)
  bool parallel = true;
  /// Optional progress reporter (not owned): each search is a phase named after its quantity.
  Progress* progress = nullptr;
  /// Return as soon as the early search has found a re-checked counterexample (the later
  /// quantities are then "not run"). FindS sets it: its REFUTED trials need no enclosures.
  bool stop_at_counterexample = false;
};

/// A rigorous lower bound of Sstar = sup{|x| : L(x) <= Lhat} found before Lhat is enclosed:
/// Lhat >= the lower end of L at sampled points of B_S, and a point z whose enclosure of L lies
/// below that value is in the sublevel set, so Sstar >= |z|. Returns S when nothing better is
/// certified (double search along rays; the bound itself is checked in interval arithmetic).
/// `clock_stopped` (optional) is set when `seconds` ran out before the fixed sample counts.
double SstarLowerBound(const Problem& p, double S, double seconds, bool* clock_stopped = nullptr);

/// Outcome of SublevelSetMissesExterior.
struct ExteriorCheck {
  bool proven = false;       ///< inf of L over {|x| >= R} > tau is proven
  std::optional<Vec> point;  ///< a point found with L <= tau (interval re-check): refutes
  long boxes = 0;            ///< boxes evaluated
  std::string reason;        ///< why nothing was proven (budget, unbounded enclosure); empty if proven
};

/// Proof that the sublevel set {L <= tau} has no point with |x| >= R (the exterior part of the
/// Sstar proof, docs/theory.md 2.3.1). |x| >= R implies |x_i| >= R / sqrt(n) for some i, so the 2n
/// slabs {+-x_i >= c} (c <= R / sqrt(n), rounded down) cover the exterior. Each is bisected depth
/// first, as a box with infinite ends ([a, inf) at max(2a, a + 1), (-inf, inf) at 0, bounded
/// sides at the midpoint, the coordinates in turn), and a box is discarded when the outward-rounded
/// EncloseL of it has lower end > tau (bounds/interval.h: interval arithmetic is a set enclosure
/// for half-lines too; an empty or unbounded-below value never discards). The lower end of L at
/// one finite point of each box that is kept is checked against tau: `point` when L <= tau there.
/// Nothing is proven when max_boxes or `seconds` run out first (typical for L whose natural
/// extension is unbounded below on half-lines, such as products of two state coordinates).
ExteriorCheck SublevelSetMissesExterior(const Problem& p, double R, double tau, long max_boxes, double seconds);

/// Box budget of the exterior part of the Sstar proof in ComputeQuantities.
inline constexpr long kSstarExteriorMaxBoxes = 20000;

/// Fixed seeds of the counterexample candidates (double sampling; never evidence): the early
/// search on shat/2 <= |x| <= S and the sampling pass of the wbar phase. Reported in provenance.
inline constexpr unsigned long long kEarlySearchSeed = 20250315;
inline constexpr unsigned long long kWbarSamplingSeed = 20250314;
/// Seed of the double local search that proposes the Sstar radius to certify (a candidate only).
inline constexpr unsigned long long kSstarEstimateSeed = 20250316;

/// All quantities of docs/theory.md 2.2 plus the search facts.
struct Quantities {
  Quantity Lhat, Sstar, Lhatstar, LipL, Lipf, Mtilde, shat, lhat, sstar, wbar;
  /// Sreach (docs/theory.md 2.3.2) = inf{R >= R_0 : L > Lhat.hi on R <= |x| <= R + shell},
  /// R_0 = max(S, Sstar_lo). Its upper end R is the first shell the Sstar search proves (before any
  /// far part of the sublevel set is looked for), its lower end R_0. Sampled states from
  /// {L <= Lhat} cannot cross a proven shell, so they stay in B_R: Lemma 1 needs no more.
  Quantity Sreach;
  /// The radius the certificate stands on: Sstar.hi when Sstar is enclosed, else Sreach.hi (then
  /// Lhatstar is the sup of L over B_Sreach); +inf when neither is available.
  double Rstar = 0.0;
  double Rc = 0.0;          ///< radius of the constants ball, Rstar + margin
  double shell = 0.0;       ///< width of the Sstar shell (= the margin, or ehat + qhat if 0)
  std::optional<DecayViolation> violation;  ///< from the wbar search
  std::vector<std::string> problems;        ///< reasons a quantity could not be computed
  /// Wall time per phase, in seconds (for provenance).
  std::vector<std::pair<std::string, double>> phase_seconds;
  /// Sampling passes that the wall clock ended before their fixed counts ("counterexample search",
  /// "Sstar lower bound"); the quantities record their own clock stops in Quantity::stopped_by.
  std::vector<std::string> clock_stopped;
  /// The quantities in the order of docs/theory.md 2.2 (Sreach after Sstar), which is the order
  /// of QuantityTable() (bounds/quantity_table.h).
  std::vector<const Quantity*> All() const;
  std::vector<Quantity*> All();
  /// True when no search and no sampling pass was ended by the clock: the same options then give
  /// the same numbers on every machine.
  bool reproducible() const;
};

/// Rigorous upper / lower bounds of the spectral norm of every matrix in the interval matrix J:
/// lower = best |J v| / |v| over a power-iteration vector and the unit vectors; upper = min of the
/// Frobenius norm, Gershgorin on J^T J and Collatz-Wielandt on |J|^T |J|.
Interval SpectralNormBound(const IMat& J);

/// Enclosure of Lipf(B_R) = sup over |x| <= R, u in U of the spectral norm of df/dx (the Lipf
/// search of ComputeQuantities). When the interval Jacobian over the whole ball is the same for
/// all of U and for the centre of U, df/dx does not depend on u and only the ball is bisected
/// (`u_independent` reports it).
BnbResult EncloseLipf(const Problem& p, double R, const BnbOptions& options, bool* u_independent = nullptr);

/// Enclosure of {w(x) : x in box} with w(x) = -min_{u in U} D_{f(x,u)} L(x) (see the file comment).
Interval EncloseDecayRate(const Problem& p, const IVec& box);

/// Inputs tried on a box with centre c when bounding w from below: bang-bang along each active
/// gradient at c for control-affine problems, else the best of the vertices (m <= 4) and the
/// centre of U by the double Dini value. A candidate choice only: soundness never depends on it.
std::vector<Vec> DecayInputCandidates(const Problem& p, const Vec& c);

/// Computes every quantity. Never throws for mathematical failures: a quantity that could not be
/// enclosed is not ok() and `problems` says why. Throws std::invalid_argument for S <= 0,
/// s <= 0 or non-finite inputs.
Quantities ComputeQuantities(const Problem& p, const QuantityOptions& options);

}  // namespace fbv::bounds

#pragma once
/// @file
/// The policies of the branch-and-bound engine (bounds/engine/search.h): how a box is bounded
/// (BoundingForm), where it is split (Splitter), and how it is shrunk before it is bounded
/// (Contractor). BnbOptions (bounds/engine/options.h) selects them; the defaults are the
/// engine's historical behaviour (centred form, widest side, no contraction), so results under a
/// box budget are the same bit for bit as before the policies existed.

#include <memory>
#include <string>
#include <vector>

#include "bounds/engine/objective.h"
#include "bounds/engine/region.h"

namespace fbv::bounds {

/// Upper bound of f over a box (for Maximize; Minimize negates f). Each form is intersected with
/// the ones before it, so a higher form is never looser than a lower one on the same box.
enum class BoundingForm {
  /// Objective::enclose only.
  kNatural,
  /// Natural intersected with the mean-value form f(c) + <g_c, x - c> + <G(X) - g_c, X - c>
  /// (needs Objective::gradient; the linear part is maximised over the box and the ball).
  kCentred,
  /// Centred intersected with the Taylor form f(c) + g(c).(x - c) + 1/2 (x - c)^T H(X) (x - c)
  /// (needs Objective::hessian; falls back to kCentred on boxes without a Hessian).
  kSecondOrder,
};
/// "natural", "centred", "second-order".
std::string ToString(BoundingForm form);

/// Which coordinate of a box is bisected (at its midpoint).
enum class Splitter {
  /// The widest side (ties: the lowest index).
  kWidest,
  /// Smear: the coordinate maximising mag(G_i(X)) * width(X_i), derivative-weighted, with the
  /// gradient enclosure G of the box (falls back to kWidest when G is missing or not finite, or
  /// when the smear coordinate is not wider than BnbOptions::min_width).
  kSmear,
};
/// "widest", "smear".
std::string ToString(Splitter splitter);

/// What a contractor sees besides the box.
struct ContractContext {
  const Objective& f;      ///< the function being maximised
  const Region& region;    ///< the search region
  /// The best value attained at a point of the region when the round started (-inf: none). The
  /// same with any number of threads (rounds are fixed batches), so contraction stays
  /// deterministic.
  double lower_bound;
};

/// Shrinks a box before it is bounded. Contract(X) replaces X by X' within X such that the sup of
/// f over X' and the region is at least the sup over X and the region, or at most the context's
/// lower bound (then nothing better than what is known is lost). Return false when no point of
/// the region that matters is left (the box is dropped). Must be a pure function of its
/// arguments (thread-safe, deterministic).
class Contractor {
 public:
  virtual ~Contractor() = default;
  /// For messages and benchmarks.
  virtual std::string name() const = 0;
  /// @return false when X holds no point that matters (X is then unspecified).
  virtual bool Contract(IVec& X, const ContractContext& context) const = 0;
};

/// Forward-backward contraction of the ball / annulus constraint inner^2 <= sum x_i^2 <= outer^2
/// on the squared norm (HC4-revise on one constraint): x_i^2 <= outer^2 - sum_{j != i} X_j^2 and
/// x_i^2 >= inner^2 - sum_{j != i} X_j^2, outward rounded. Removes only points outside the region.
std::shared_ptr<const Contractor> NormContractor();

/// Monotonicity: when the gradient enclosure of f over X has one sign in coordinate i, the box is
/// reduced to its face where f is largest, provided every point of X and the region moved onto
/// that face stays in the region (then every point is beaten by one on the face; Lebourg's
/// mean-value theorem makes this hold for Clarke gradients too). That proviso holds for box
/// coordinates (not under the norm), and for norm coordinates when the outward-rounded squared
/// norm of the moved box stays within [inner^2, outer^2]. Regions with level constraints are
/// never reduced (h is opaque: moving x_i may leave the band). Needs Objective::gradient.
std::shared_ptr<const Contractor> MonotonicityContractor();

/// Contraction against the current bound: the points of X where f cannot reach the lower bound
/// lo of the context are removed, coordinate by coordinate, with the mean-value form
/// f(x) <= f(c) + sum_j G_j(X) (x_j - c_j) (c the centre of X): where G_i(X) has one sign,
/// f(x) >= lo needs max over g in G_i of g (x_i - c_i) >= lo - f(c) - sum_{j != i} sup G_j (X_j - c_j),
/// a bound on x_i (outward rounded). The removed points have f < lo, a value attained in the
/// region, so the sup is not lost. Needs Objective::gradient.
std::shared_ptr<const Contractor> BoundContractor();

}  // namespace fbv::bounds

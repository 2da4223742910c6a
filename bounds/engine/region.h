#pragma once
/// @file
/// The search region of the engine: a box intersected with a ball or an annulus in the leading
/// coordinates and with level constraints lo <= h(x) <= hi (sublevel bands). Outward-rounded tests
/// only: PossiblyMeets never drops a box that meets the region, CertainlyContains never accepts a
/// point outside it.

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bounds/problem.h"

namespace fbv::bounds {

/// A constraint lo <= h(x) <= hi of a region (for example a sublevel band {a <= L(x) <= b},
/// docs/theory.md section 10). `h` must return a rigorous enclosure of {h(x) : x in box}; an empty
/// or NaN enclosure never discards a box (and never certifies that a point lies in the region).
struct LevelConstraint {
  std::string name;                          ///< for messages ("L band")
  std::function<Interval(const IVec&)> h;    ///< enclosure of h over a box (point boxes included)
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  /// False when the outward-rounded enclosure of h over b misses [lo, hi].
  bool PossiblyMeets(const IVec& b) const;
  /// True when h at the point is certainly in [lo, hi].
  bool CertainlyContains(const Vec& p) const;
};

/// The search region: `box`, intersected with {inner <= |x_{0..ball_dims-1}| <= outer} unless
/// kind is kBox, and with every level constraint. Radii in the units of those coordinates ([x]).
struct Region {
  enum class Kind { kBox, kBall, kAnnulus };
  Kind kind = Kind::kBox;
  IVec box;
  int ball_dims = 0;
  double inner = 0.0;
  double outer = 0.0;
  /// Further constraints lo <= h(x) <= hi (sublevel bands); empty for the plain geometric regions.
  std::vector<LevelConstraint> constraints;

  /// {|x| <= R} in R^n, times `extra` (e.g. the input box U) in the trailing coordinates.
  static Region Ball(int n, double R, const std::vector<Interval>& extra = {});
  /// {inner <= |x| <= outer} in R^n, times `extra`.
  static Region Annulus(int n, double inner, double outer, const std::vector<Interval>& extra = {});
  /// A plain box.
  static Region Box(const IVec& box);
  /// This region intersected with {lo <= h(x) <= hi}.
  Region With(LevelConstraint c) const;

  /// False when an outward-rounded test proves that `b` misses the region.
  bool PossiblyMeets(const IVec& b) const;
  /// True when the point is certainly in the region (outward-rounded test).
  bool CertainlyContains(const Vec& p) const;
  /// Validates radii and dimensions; a message for bad input, nullopt when fine.
  std::optional<std::string> Validate() const;
  /// The number of leading coordinates under the norm constraint (0 for a box).
  int NormDims() const { return kind == Kind::kBox ? 0 : ball_dims; }
};

namespace engine {

/// sum_{i < k} b_i^2, outward rounded.
Interval SumSquares(const IVec& b, int k);

/// Rigorous upper end of sup over {x in X and region} of <g, x - c> (the box, and for a ball or
/// an annulus also the ball |x| <= outer and the half-space that contains the box's part of the
/// annulus; level constraints are ignored, which only enlarges the set).
double LinearSup(const Vec& g, const Vec& c, const IVec& X, const Region& region);

/// A point of the region near p (p itself, or its radial projection onto the ball / annulus),
/// checked with Region::CertainlyContains; nullopt when none was found.
std::optional<Vec> ProjectIntoRegion(Vec p, const Region& region);

}  // namespace engine
}  // namespace fbv::bounds

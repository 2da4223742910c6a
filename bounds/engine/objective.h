#pragma once
/// @file
/// What the engine needs of the function f: enclosures over boxes, and optionally first- and
/// second-order information for the centred and Taylor forms, the smear splitter and the
/// monotonicity contractor.

#include <functional>

#include "bounds/problem.h"

namespace fbv::bounds {

/// What branch and bound needs of the function f.
struct Objective {
  /// Enclosure of {f(x) : x in box} (natural form). Required. NaN/empty is allowed and makes the
  /// enclosure unbounded on that box.
  std::function<Interval(const IVec&)> enclose;
  /// Optional: enclosure of the (Clarke) gradient of f over the box, one entry per coordinate.
  std::function<IVec(const IVec&)> gradient;
  /// Optional: rigorous enclosure of f at a point (default: enclose of the point box).
  std::function<Interval(const Vec&)> at_point;
  /// Optional: enclosure of the Hessian of f over the box (d x d, symmetric in value: entry (i, j)
  /// encloses d^2 f / dx_i dx_j at every point of the box). Used by the second-order (Taylor) form
  /// f(c) + g(c).(x - c) + 1/2 (x - c)^T H(X) (x - c) when BnbOptions::form selects it. Only for
  /// functions that are C^2 on the box; a nonsmooth f (min-type CLF) must leave it empty or return
  /// an empty matrix (size 0) on boxes where it is not C^2: the engine then uses the first-order
  /// forms on that box.
  std::function<IMat(const IVec&)> hessian;
  /// Optional: rigorous enclosure of the gradient at a point (for the Taylor form's g(c); default:
  /// `gradient` of the point box).
  std::function<IVec(const Vec&)> gradient_at_point;
};

}  // namespace fbv::bounds

#pragma once
/// @file
/// One step of the engine on one box: contract it, bound f over it with the selected form, find
/// a point of the region in it with its value, and choose where it would be split. A pure
/// function of its arguments (thread-safe), so rounds can evaluate boxes in any order.

#include <optional>
#include <vector>

#include "bounds/engine/options.h"

namespace fbv::bounds::engine {

/// A box waiting in the queue with its upper bound and the coordinate it will be split on
/// (-1: the widest side, chosen when it is popped).
struct Node {
  IVec box;
  double upper = std::numeric_limits<double>::infinity();
  int split = -1;
};

/// One evaluated box: its upper bound and, when found, a point of the region with its value.
struct Evaluated {
  Node node;
  bool meets = true;   ///< false: the box (after contraction) misses the region and is dropped
  bool nan = false;    ///< some enclosure was empty/NaN
  std::optional<Vec> point;
  Interval point_value{0.0};
};

/// The policies EvaluateBox applies (a view of BnbOptions).
struct EvalPolicy {
  BoundingForm form = BoundingForm::kCentred;
  Splitter splitter = Splitter::kWidest;
  const std::vector<std::shared_ptr<const Contractor>>* contractors = nullptr;
  double min_width = 0.0;
  /// From BnbOptions: kNatural when mean_value is false.
  static EvalPolicy From(const BnbOptions& o);
};

/// Contracts, bounds and samples the box X (for the sup of f). `lower_bound` is the best point
/// value known when the round started (for contractors).
Evaluated EvaluateBox(const Objective& f, const Region& region, const IVec& X, const EvalPolicy& policy,
                      double lower_bound);

/// The widest coordinate of X (ties: the lowest index).
int WidestCoordinate(const IVec& X);

/// The coordinate the splitter picks for X given the gradient enclosure G (may be null).
int SplitCoordinate(const IVec& X, const IVec* G, Splitter splitter, double min_width);

}  // namespace fbv::bounds::engine

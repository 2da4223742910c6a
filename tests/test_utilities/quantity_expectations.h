#pragma once
/// @file
/// Shared by the quantity tests: the configuration of docs/theory.md section 8 and a check that a
/// certified end is safe and tight.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bounds/quantities.h"

namespace fbv::bounds::test {

/// docs/theory.md section 8: S = 1, s = 0.4, ehat = qhat = 0.05, constants on B_Sstar (margin 0).
inline QuantityOptions SeedExampleOptions(double tol, double budget_seconds) {
  QuantityOptions o;
  o.S = Interval(1.0);
  o.s = Exact(2, 5);
  o.ehat = Exact(1, 20);
  o.qhat = Exact(1, 20);
  o.margin = 0.0;
  o.tol = tol;
  o.budget_seconds = budget_seconds;
  return o;
}

/// The same under the deterministic budget: `max_boxes` per search and no clock, so that the
/// numbers the tests compare are the same on every machine and under any load.
inline QuantityOptions SeedExampleBoxOptions(double tol, long max_boxes = QuantityOptions{}.max_boxes) {
  QuantityOptions o = SeedExampleOptions(tol, std::numeric_limits<double>::infinity());
  o.max_boxes = max_boxes;
  return o;
}

/// The certificate's end is on the safe side of the exact value and within rel of it.
inline ::testing::AssertionResult SafeAndTight(const Quantity& q, double exact, double rel) {
  if (!q.ok()) return ::testing::AssertionFailure() << q.name << " not finite (" << q.stop << ")";
  const double v = q.rigorous();
  const bool safe = q.side == RigorousSide::kUpper ? v >= exact : v <= exact;
  if (!safe || std::abs(v - exact) > rel * std::abs(exact))
    return ::testing::AssertionFailure() << q.name << " = [" << q.enclosure.lower() << ", "
                                         << q.enclosure.upper() << "] vs exact " << exact;
  return ::testing::AssertionSuccess();
}

}  // namespace fbv::bounds::test

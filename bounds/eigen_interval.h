#pragma once
/// @file
/// Eigen::NumTraits for the interval scalar, so that Eigen vectors and matrices of Interval work
/// for arithmetic (sums, products). Do not use pivoting decompositions or maxCoeff on them: they
/// compare scalars, and interval comparisons are not a total order.

#include <Eigen/Core>

#include "bounds/interval.h"

namespace Eigen {
template <>
struct NumTraits<fbv::bounds::Interval> : GenericNumTraits<fbv::bounds::Interval> {
  using Real = fbv::bounds::Interval;
  using NonInteger = fbv::bounds::Interval;
  using Nested = fbv::bounds::Interval;
  using Literal = fbv::bounds::Interval;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = 10,
    MulCost = 10
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(-std::numeric_limits<double>::max()); }
  static inline int digits10() { return 15; }
};
}  // namespace Eigen

#pragma once
/// @file
/// Small numeric helpers on Eigen vectors of Interval, written once for bounds/, clf/ and verify/:
/// point boxes, dot products and Euclidean norms, all outward rounded (bounds/interval.h).

#include <Eigen/Core>

#include "bounds/eigen_interval.h"
#include "bounds/interval.h"

namespace fbv::bounds {

/// The degenerate box {x} (each component the point interval x_i).
inline Eigen::Matrix<Interval, Eigen::Dynamic, 1> PointBox(const Eigen::VectorXd& x) {
  Eigen::Matrix<Interval, Eigen::Dynamic, 1> b(x.size());
  for (int i = 0; i < x.size(); ++i) b[i] = Interval(x[i]);
  return b;
}

/// Enclosure of {<a, b>} over the boxes a, b (same size); empty when a component is.
inline Interval Dot(const Eigen::Matrix<Interval, Eigen::Dynamic, 1>& a,
                    const Eigen::Matrix<Interval, Eigen::Dynamic, 1>& b) {
  Interval d(0.0);
  for (int i = 0; i < a.size(); ++i) d += a[i] * b[i];
  return d;
}

/// Enclosure of {|v|^2 : v in the box} (tight per component: Square, not v_i * v_i).
inline Interval SquaredNorm(const Eigen::Matrix<Interval, Eigen::Dynamic, 1>& v) {
  Interval q(0.0);
  for (int i = 0; i < v.size(); ++i) q += Square(v[i]);
  return q;
}

/// Enclosure of {|v| : v in the box} (Euclidean norm).
inline Interval Norm(const Eigen::Matrix<Interval, Eigen::Dynamic, 1>& v) { return sqrt(SquaredNorm(v)); }

/// Outward enclosure of the Euclidean norm of a point.
inline Interval Norm(const Eigen::VectorXd& x) { return Norm(PointBox(x)); }

}  // namespace fbv::bounds

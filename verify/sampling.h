#pragma once
/// @file
/// Random states for the sampled checks of verify/ (candidates only, never certificates).

#include <cmath>
#include <random>

#include "bounds/problem.h"

namespace fbv::verify {

/// A direction uniform on the unit sphere of R^n.
inline bounds::Vec RandomUnit(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> normal;
  bounds::Vec g(n);
  do {
    for (int i = 0; i < n; ++i) g[i] = normal(rng);
  } while (g.norm() == 0);
  return g.normalized();
}

/// Uniform in the annulus lo <= |x| <= R of R^n (the ball when lo = 0).
inline bounds::Vec RandomInAnnulus(std::mt19937_64& rng, int n, double lo, double R) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double a = std::pow(lo, n), b = std::pow(R, n);
  return std::pow(a + (b - a) * uniform(rng), 1.0 / n) * RandomUnit(rng, n);
}

}  // namespace fbv::verify

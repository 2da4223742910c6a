#include "verify/endi_obc.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "clf/endi.h"
#include "clf/endi_problem.h"

namespace fbv::verify {

namespace {

constexpr int kGrid = 720;

struct Trig {
  std::array<double, kGrid> c, s;
  Trig() {
    for (int j = 0; j < kGrid; ++j) {
      const double lam = 2 * std::numbers::pi * j / kGrid;
      c[j] = std::cos(lam);
      s[j] = std::sin(lam);
    }
  }
};

const Trig& GridTrig() {
  static const Trig trig;
  return trig;
}

double DistToInterval(double v, double centre, double half) {
  const double d = std::abs(v - centre) - half;
  return d > 0 ? d : 0.0;
}

/// The reduced objective at (cos lambda, sin lambda), from the coefficient form of G at
/// (phi', eta): FTilde = p0 + bF.v and kappa - eta = K v - r.
double Reduced(const clf::endi::Coefficients<double>& k, double delta, double c, double s) {
  const double ft = k.p0 + k.bF1 * c + k.bF2 * s;
  const double d1 = DistToInterval(k.K11 * c + k.K12 * s, k.r1, delta);
  const double d2 = DistToInterval(k.K21 * c + k.K22 * s, k.r2, delta);
  return ft + 0.5 * (d1 * d1 + d2 * d2);
}

}  // namespace

bool IsEndiProblem(const bounds::Problem& problem) {
  return bounds::FindCapability<clf::EndiModel>(problem) != nullptr;
}

bounds::Vec EndiObcInput(const bounds::Vec& x, double delta, double* value) {
  const clf::endi::State<double> xp{x[0] + delta * x[3], x[1] + delta * x[4],
                                     x[2] + delta * (x[0] * x[4] - x[3] * x[1]), x[3], x[4]};
  const clf::endi::Coefficients<double> coef = clf::endi::CalcCoefficients(xp);
  const Trig& trig = GridTrig();
  std::array<double, kGrid> vals;
  for (int j = 0; j < kGrid; ++j) vals[j] = Reduced(coef, delta, trig.c[j], trig.s[j]);
  // Best three local minima of the periodic grid.
  std::vector<int> minima;
  for (int j = 0; j < kGrid; ++j) {
    const double prev = vals[(j + kGrid - 1) % kGrid], next = vals[(j + 1) % kGrid];
    if (vals[j] <= prev && vals[j] <= next) minima.push_back(j);
  }
  std::sort(minima.begin(), minima.end(), [&](int a, int b) { return vals[a] < vals[b]; });
  if (minima.size() > 3) minima.resize(3);
  const double h = 2 * std::numbers::pi / kGrid;
  const auto f = [&](double lam) { return Reduced(coef, delta, std::cos(lam), std::sin(lam)); };
  double best_lam = 0, best = std::numeric_limits<double>::infinity();
  for (int j : minima) {
    double a = h * (j - 1), b = h * (j + 1);
    const double g = (std::sqrt(5.0) - 1) / 2;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = f(x1), f2 = f(x2);
    for (int it = 0; it < 60 && b - a > 1e-13; ++it) {
      if (f1 < f2) {
        b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(x1);
      } else {
        a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(x2);
      }
    }
    const double lam = f1 < f2 ? x1 : x2;
    const double v = std::min({f1, f2, vals[j]});
    if (v < best) best = v, best_lam = (v == vals[j]) ? h * j : lam;
  }
  const auto k = clf::endi::Kappa(xp[0], xp[1], xp[2], std::cos(best_lam), std::sin(best_lam));
  bounds::Vec u(2);
  for (int i = 0; i < 2; ++i) u[i] = std::clamp((k[i] - xp[3 + i]) / delta, -1.0, 1.0);
  *value = best;
  return u;
}

}  // namespace fbv::verify

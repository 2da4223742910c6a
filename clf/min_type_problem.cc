#include "clf/min_type_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fbv::clf {

using bounds::Interval;
using bounds::IVec;
using bounds::Vec;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

/// l wrapped by the width of `inner` when `periodic`, then clamped to `inner`.
double WrapIntoRange(double l, const Interval& inner, bool periodic) {
  const double a = inner.lower(), b = inner.upper();
  if (l >= a && l <= b) return l;
  if (periodic && b > a && std::isfinite(l)) {
    const double p = b - a;
    l = a + std::fmod(std::fmod(l - a, p) + p, p);
  }
  return std::clamp(l, a, b);
}
}  // namespace

double MinTypeProblem::EvalDGDLambda(const Vec& x, double lambda) const {
  const double h = 1e-6 * (1.0 + std::abs(lambda));
  return (EvalG(x, lambda + h) - EvalG(x, lambda - h)) / (2.0 * h);
}

Interval MinTypeProblem::EncloseDGDLambda(const IVec&, const Interval&) const {
  return Interval(-kInf, kInf);
}

std::pair<double, double> MinTypeProblem::RefineBasin(const Vec& x, double a, double m,
                                                      double b) const {
  const Interval inner = lambda_inner_range();
  const bool periodic = lambda_periodic();
  const auto inside = [&](double l) { return WrapIntoRange(l, inner, periodic); };
  const auto G = [&](double l) { return EvalG(x, inside(l)); };
  // Golden section on [a, b] (G is unimodal there for a fine enough grid), keeping m as a start.
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = a, hi = b;
  double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
  double f1 = G(x1), f2 = G(x2);
  double best = m, fbest = G(m);
  for (int it = 0; it < 200 && hi - lo > 1e-12 * (1.0 + std::abs(lo)); ++it) {
    if (f1 < f2) {
      hi = x2; x2 = x1; f2 = f1;
      x1 = hi - gr * (hi - lo); f1 = G(x1);
    } else {
      lo = x1; x1 = x2; f1 = f2;
      x2 = lo + gr * (hi - lo); f2 = G(x2);
    }
  }
  for (double c : {x1, x2}) {
    const double fc = G(c);
    if (fc < fbest) { best = c; fbest = fc; }
  }
  // Newton polish on dG/dlambda = 0, accepted only when it stays in [a, b] and does not increase G.
  for (int it = 0; it < 3; ++it) {
    const double h = 1e-5 * (1.0 + std::abs(best));
    const double d1 = EvalDGDLambda(x, inside(best));
    const double d2 = (EvalDGDLambda(x, inside(best + h)) - EvalDGDLambda(x, inside(best - h))) / (2.0 * h);
    if (!(d2 > 0.0)) break;
    const double next = best - d1 / d2;
    if (!(next >= a && next <= b)) break;
    const double fn = G(next);
    if (!(fn <= fbest)) break;
    best = next; fbest = fn;
  }
  return {inside(best), fbest};
}

bounds::ClfPoint MinTypeProblem::EvalL(const Vec& x) const {
  // Only parameter values inside Lambda: G at any other value is no upper bound of L.
  const Interval inner = lambda_inner_range();
  const double a = inner.lower(), b = inner.upper();
  const bool periodic = lambda_periodic();
  const int n = std::max(options_.grid_points, 8);
  const double h = (b - a) / (periodic ? n : n - 1);
  const auto grid = [&](int i) { return !periodic && i == n - 1 ? b : std::min(a + h * i, b); };
  std::vector<double> g(n);
  for (int i = 0; i < n; ++i) g[i] = EvalG(x, grid(i));
  const double gmin_grid = *std::min_element(g.begin(), g.end());
  const double gmax_grid = *std::max_element(g.begin(), g.end());

  bounds::ClfPoint out;
  const auto tol = [&](double v) { return options_.value_rel_tol * (1.0 + std::abs(v)); };
  if (!std::isfinite(gmin_grid)) {
    out.value = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  if (gmax_grid - gmin_grid <= tol(gmin_grid)) {
    // Degenerate: G constant in lambda (within tolerance); report representatives.
    out.value = gmin_grid;
    const int k = std::max(1, options_.representatives);
    for (int j = 0; j < k; ++j) {
      const double l = std::clamp(a + (b - a) * j / (periodic ? k : std::max(1, k - 1)), a, b);
      out.lambda_minimizers.push_back(l);
      out.active_gradients.push_back(EvalGradXG(x, l));
    }
    return out;
  }
  std::vector<std::pair<double, double>> cands;
  for (int i = 0; i < n; ++i) {
    const bool has_prev = periodic || i > 0, has_next = periodic || i + 1 < n;
    const double gp = has_prev ? g[(i + n - 1) % n] : kInf;
    const double gn = has_next ? g[(i + 1) % n] : kInf;
    if (!(g[i] <= gp && g[i] <= gn)) continue;
    const double li = grid(i);
    // Non-periodic: the basin stays inside [a, b]; periodic: it may cross the wrap point and
    // RefineBasin evaluates G only at wrapped points.
    double lo = has_prev ? li - h : li, hi = has_next ? li + h : li;
    if (!periodic) {
      lo = std::max(lo, a);
      hi = std::min(hi, b);
    }
    if (hi > lo) {
      cands.push_back(RefineBasin(x, lo, li, hi));
    } else {
      cands.emplace_back(li, g[i]);
    }
  }
  double best = kInf;
  for (const auto& c : cands) best = std::min(best, c.second);
  out.value = best;
  std::sort(cands.begin(), cands.end());
  for (const auto& c : cands) {
    if (c.second > best + tol(best)) continue;
    if (!out.lambda_minimizers.empty() && std::abs(c.first - out.lambda_minimizers.back()) < 1e-7) continue;
    out.lambda_minimizers.push_back(c.first);
    out.active_gradients.push_back(EvalGradXG(x, c.first));
  }
  if (periodic && out.lambda_minimizers.size() > 1 &&
      std::abs(out.lambda_minimizers.front() + (b - a) - out.lambda_minimizers.back()) < 1e-7) {
    out.lambda_minimizers.pop_back();
    out.active_gradients.pop_back();
  }
  return out;
}

LambdaCover MinTypeProblem::EncloseCover(const IVec& box) const {
  struct Cell {
    Interval lam;
    double lb;
    int depth;
  };
  const Interval range = lambda_range();
  const Interval inner = lambda_inner_range();
  const int n0 = std::max(1, options_.initial_cells);
  double ub = kInf;
  bool failed = false;
  int evaluations = 0;

  // Evaluates a cell: lower bound by the natural and the mean-value form; the upper bound of G at
  // the point of Lambda nearest to the midpoint improves ub (the midpoint itself, unless the cell
  // reaches past the inner range: a cell of width 1 ulp at an end has its midpoint at an end of
  // lambda_range(), which need not lie in Lambda). Returns whether the cell is worth bisecting.
  const auto evaluate = [&](const Interval& lam, double& lb) {
    ++evaluations;
    const Interval gn = EncloseG(box, lam);
    const double mid = bounds::Mid(lam);
    const Interval gm = EncloseG(box, Interval(mid));
    const Interval dg = EncloseDGDLambda(box, lam);
    const double inside = std::clamp(mid, inner.lower(), inner.upper());
    const Interval gi = inside == mid ? gm : EncloseG(box, Interval(inside));
    if (bounds::IsEmpty(gn) || bounds::IsEmpty(gm) || bounds::IsEmpty(gi)) {
      failed = true;
      lb = -kInf;
      return false;
    }
    ub = std::min(ub, gi.upper());
    lb = gn.lower();
    if (bounds::IsFinite(dg)) {
      const Interval mv = gm + dg * (lam - Interval(mid));
      if (!bounds::IsEmpty(mv)) lb = std::max(lb, mv.lower());
    }
    const double slack = gm.lower() - lb;
    return slack > 0.25 * bounds::Width(gm) + 1e-15 * (1.0 + std::abs(gm.lower()));
  };

  std::vector<Cell> current, next, done;
  std::vector<char> refinable;
  for (int k = 0; k < n0; ++k) {
    const Interval a = Interval(range.lower()) + (Interval(range.upper()) - Interval(range.lower())) *
                                                   Interval(static_cast<double>(k)) / Interval(static_cast<double>(n0));
    const Interval b = Interval(range.lower()) + (Interval(range.upper()) - Interval(range.lower())) *
                                                   Interval(static_cast<double>(k + 1)) / Interval(static_cast<double>(n0));
    const Interval lam(k == 0 ? range.lower() : a.lower(), k + 1 == n0 ? range.upper() : b.upper());
    double lb;
    const bool r = evaluate(lam, lb);
    current.push_back({lam, lb, 0});
    refinable.push_back(r);
  }
  while (!current.empty() && !failed) {
    next.clear();
    std::vector<char> next_ref;
    for (std::size_t i = 0; i < current.size(); ++i) {
      const Cell& c = current[i];
      if (c.lb > ub) continue;
      if (!refinable[i] || c.depth >= options_.max_depth || evaluations >= options_.max_evaluations) {
        done.push_back(c);
        continue;
      }
      const double m = bounds::Mid(c.lam);
      for (const Interval& half : {Interval(c.lam.lower(), m), Interval(m, c.lam.upper())}) {
        double lb;
        const bool r = evaluate(half, lb);
        next.push_back({half, lb, c.depth + 1});
        next_ref.push_back(r);
      }
    }
    current.swap(next);
    refinable.swap(next_ref);
  }
  LambdaCover out;
  if (failed) {
    out.L = Interval::empty();
    return out;
  }
  double lo = kInf;
  for (const Cell& c : done) {
    if (c.lb > ub) continue;
    lo = std::min(lo, c.lb);
    out.cells.push_back(c.lam);
  }
  std::sort(out.cells.begin(), out.cells.end(),
            [](const Interval& p, const Interval& q) { return p.lower() < q.lower(); });
  out.L = Interval(lo, ub);
  return out;
}

Interval MinTypeProblem::EncloseL(const IVec& box) const { return EncloseCover(box).L; }

std::vector<IVec> MinTypeProblem::EncloseGradients(const IVec& box) const {
  const LambdaCover cover = EncloseCover(box);
  std::vector<IVec> out;
  if (bounds::IsEmpty(cover.L)) return out;
  for (const Interval& cell : cover.cells) out.push_back(EncloseGradXG(box, cell));
  return out;
}

}  // namespace fbv::clf

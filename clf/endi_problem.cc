#include "clf/endi_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fbv::clf {

using bounds::FastInterval;
using bounds::Interval;
using bounds::IVec;
using bounds::Vec;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- double: trust-region subproblem on the circle ---------------------------------------------

/// G(lambda) = beta0 + b1 c + b2 s + beta3 cos 2lambda + beta4 sin 2lambda, with the 2x2 data of
/// the quadratic form v^T A v / 2 + b.v.
template <typename T>
struct Trig {
  T beta0, b1, b2, beta3, beta4;
  T A11, A12, A22;
};

template <typename T>
Trig<T> CalcTrig(const endi::Coefficients<T>& k) {
  using endi::Sq;
  Trig<T> t;
  t.A11 = Sq(k.K11) + Sq(k.K21);
  t.A22 = Sq(k.K12) + Sq(k.K22);
  t.A12 = k.K11 * k.K12 + k.K21 * k.K22;
  t.b1 = k.bF1 - (k.K11 * k.r1 + k.K21 * k.r2);
  t.b2 = k.bF2 - (k.K12 * k.r1 + k.K22 * k.r2);
  t.beta0 = k.p0 + (Sq(k.r1) + Sq(k.r2)) / T(2.0) + (t.A11 + t.A22) / T(4.0);
  t.beta3 = (t.A11 - t.A22) / T(4.0);
  t.beta4 = t.A12 / T(2.0);
  return t;
}

endi::State<double> ToState(const Vec& x) {
  if (x.size() != endi::kNumStates)
    throw std::invalid_argument("endi: state of dimension " + std::to_string(x.size()) + ", expected 5");
  return {x[0], x[1], x[2], x[3], x[4]};
}

/// Solves g1^2/mu^2 + g2^2/(d+mu)^2 = 1 for mu in (lo, hi) where the residual
/// psi(mu) = 1/n(mu) - 1 changes sign (increasing: psi(lo) < 0 < psi(hi) when `increasing`).
double SolveSecular(double g1, double g2, double d, double lo, double hi, bool increasing) {
  const auto psi = [&](double mu, double* dpsi) {
    const double t1 = g1 / mu, t2 = g2 / (d + mu);
    const double n2 = t1 * t1 + t2 * t2;
    const double n = std::sqrt(n2);
    const double dn = (-t1 * t1 / mu - t2 * t2 / (d + mu)) / n;
    *dpsi = -dn / n2;
    return 1.0 / n - 1.0;
  };
  double mu = 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    double dp;
    const double p = psi(mu, &dp);
    if (p == 0.0) return mu;
    if ((p < 0.0) == increasing) lo = mu; else hi = mu;
    double next = mu - p / dp;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - mu) <= 1e-16 * std::abs(mu) || hi - lo <= 1e-16 * std::abs(mu)) return next;
    mu = next;
  }
  return mu;
}

double Wrap(double l) {
  l = std::fmod(l, kTwoPi);
  if (l < 0.0) l += kTwoPi;
  if (l >= kTwoPi) l = 0.0;
  return l;
}

/// Newton polish of a stationary point of the trigonometric form; returns (lambda, G).
std::pair<double, double> Polish(const endi::State<double>& x, const Trig<double>& t, double l) {
  for (int it = 0; it < 3; ++it) {
    const double c = std::cos(l), s = std::sin(l);
    const double c2 = c * c - s * s, s2 = 2.0 * c * s;
    const double d1 = -t.b1 * s + t.b2 * c - 2.0 * t.beta3 * s2 + 2.0 * t.beta4 * c2;
    const double d2 = -t.b1 * c - t.b2 * s - 4.0 * t.beta3 * c2 - 4.0 * t.beta4 * s2;
    if (!(d2 > 0.0)) break;
    const double step = d1 / d2;
    if (!(std::abs(step) < 0.2)) break;
    l -= step;
    if (std::abs(step) < 1e-15) break;
  }
  l = Wrap(l);
  return {l, endi::G(x, std::cos(l), std::sin(l))};
}

}  // namespace

EndiMinimum MinimizeEndiG(const endi::State<double>& x, bool all, double rel_tol,
                          int representatives) {
  const endi::Coefficients<double> k = endi::CalcCoefficients(x);
  const Trig<double> t = CalcTrig(k);
  EndiMinimum out;
  const double amplitude = std::abs(t.b1) + std::abs(t.b2) + std::abs(t.beta3) + std::abs(t.beta4);
  if (2.0 * amplitude <= rel_tol * (1.0 + std::abs(t.beta0))) {
    out.degenerate = true;
    double best = kInf;
    const int r = std::max(1, representatives);
    for (int j = 0; j < r; ++j) {
      const double l = kTwoPi * j / r;
      out.minimizers.push_back(l);
      best = std::min(best, endi::G(x, std::cos(l), std::sin(l)));
    }
    out.value = best;
    return out;
  }
  // Eigen-decomposition of A: a1 = tr/2 - rad (eigenvector e1), a2 = tr/2 + rad (e2).
  const double dlt = 0.5 * (t.A11 - t.A22);
  const double rad = std::hypot(dlt, t.A12);
  const double d = 2.0 * rad;
  double e1x = 1.0, e1y = 0.0, e2x = 0.0, e2y = 1.0;
  if (rad > 0.0) {
    const double psi = 0.5 * std::atan2(t.A12, dlt);
    e2x = std::cos(psi); e2y = std::sin(psi);
    e1x = -e2y; e1y = e2x;
  }
  const double g1 = e1x * t.b1 + e1y * t.b2, g2 = e2x * t.b1 + e2y * t.b2;
  const double gn = std::hypot(g1, g2);
  const double tiny = 1e-300 + 1e-17 * gn;

  std::vector<std::pair<double, double>> ys;  // candidate points y in the eigenbasis
  const auto add_mu = [&](double mu) {
    double y1 = -g1 / mu, y2 = -g2 / (d + mu);
    const double n = std::hypot(y1, y2);
    ys.emplace_back(y1 / n, y2 / n);
  };
  if (std::abs(g1) > tiny) {
    if (d == 0.0) {
      ys.emplace_back(-g1 / gn, -g2 / gn);
    } else {
      add_mu(SolveSecular(g1, g2, d, std::abs(g1) * (1.0 - 1e-15), gn * (1.0 + 1e-15), true));
      if (all && std::abs(g2) > tiny) {
        const double rho = std::cbrt((g1 * g1) / (g2 * g2));
        const double mum = -rho * d / (1.0 + rho);
        const double t1 = g1 / mum, t2 = g2 / (d + mum);
        if (t1 * t1 + t2 * t2 < 1.0) {
          add_mu(SolveSecular(g1, g2, d, -d, mum, true));
          add_mu(SolveSecular(g1, g2, d, mum, 0.0, false));
        }
      }
    }
  } else {
    // Hard case: b has no component along the eigenvector of the least eigenvalue.
    if (std::abs(g2) >= d) {
      ys.emplace_back(0.0, g2 > 0.0 ? -1.0 : 1.0);
    } else {
      const double y2 = -g2 / d, y1 = std::sqrt(std::max(0.0, 1.0 - y2 * y2));
      ys.emplace_back(y1, y2);
      ys.emplace_back(-y1, y2);
    }
  }
  std::vector<std::pair<double, double>> cands;
  for (const auto& [y1, y2] : ys) {
    const double v1 = y1 * e1x + y2 * e2x, v2 = y1 * e1y + y2 * e2y;
    cands.push_back(Polish(x, t, std::atan2(v2, v1)));
  }
  double best = kInf;
  for (const auto& c : cands) best = std::min(best, c.second);
  out.value = best;
  if (!all) {
    for (const auto& c : cands)
      if (c.second == best) { out.minimizers.push_back(c.first); break; }
    return out;
  }
  std::sort(cands.begin(), cands.end());
  const double tol = rel_tol * (1.0 + std::abs(best));
  for (const auto& c : cands) {
    if (c.second > best + tol) continue;
    bool dup = false;
    for (double m : out.minimizers) {
      const double dl = std::abs(m - c.first);
      if (std::min(dl, kTwoPi - dl) < 1e-7) dup = true;
    }
    if (!dup) out.minimizers.push_back(c.first);
  }
  return out;
}

// ---- interval: precomputed lambda cells ---------------------------------------------------------

namespace {

constexpr int kCells0 = 16;     // cells at level 0
constexpr int kTableLevels = 10; // levels 0..kTableLevels-1 are tabulated
constexpr int kMaxLevel = 22;

/// Enclosures over one lambda cell [2 pi k / N, 2 pi (k+1) / N] (N = kCells0 2^level) and at its
/// midpoint, stored as plain doubles (lo, hi).
struct CellData {
  double c[2], s[2], c2[2], s2[2];      // cos, sin, cos 2l, sin 2l over the cell
  double cm[2], sm[2], c2m[2], s2m[2];  // the same at the exact midpoint
  double hw;                            // upper bound of the half width
};

void Store(const Interval& v, double out[2]) {
  out[0] = v.lower();
  out[1] = v.upper();
}

CellData MakeCell(int level, long long k) {
  const long long n = static_cast<long long>(kCells0) << level;
  const Interval pi = bounds::Pi();
  const Interval a = pi * bounds::Exact(2 * k, n), b = pi * bounds::Exact(2 * (k + 1), n);
  const Interval lam(a.lower(), b.upper());
  const Interval mid = pi * bounds::Exact(2 * k + 1, n);
  CellData cd;
  Store(cos(lam), cd.c);
  Store(sin(lam), cd.s);
  Store(cos(Interval(2.0) * lam), cd.c2);
  Store(sin(Interval(2.0) * lam), cd.s2);
  Store(cos(mid), cd.cm);
  Store(sin(mid), cd.sm);
  Store(cos(Interval(2.0) * mid), cd.c2m);
  Store(sin(Interval(2.0) * mid), cd.s2m);
  cd.hw = (pi / Interval(static_cast<double>(n))).upper();
  return cd;
}

const std::vector<CellData>& CellTable() {
  static const std::vector<CellData> table = [] {
    std::vector<CellData> t;
    t.reserve(static_cast<std::size_t>(kCells0) * ((1u << kTableLevels) - 1));
    for (int level = 0; level < kTableLevels; ++level)
      for (long long k = 0; k < (static_cast<long long>(kCells0) << level); ++k)
        t.push_back(MakeCell(level, k));
    return t;
  }();
  return table;
}

std::size_t TableIndex(int level, long long k) {
  return static_cast<std::size_t>(kCells0) * ((std::size_t{1} << level) - 1) + static_cast<std::size_t>(k);
}

inline FastInterval FI(const double v[2]) { return FastInterval(v[0], v[1], true); }

void Store(const FastInterval& v, double out[2]) {
  out[0] = v.lower();
  out[1] = v.upper();
}

/// Enclosures of cos t and sin t for a small interval t (|t| <= 1e-2): Taylor polynomials with
/// Lagrange remainders, |R_cos| <= h^4/24 and |R_sin| <= h^5/120 for |t| <= h. No C library call,
/// so no rounding-mode switch. @pre an UpwardScope is alive.
void SmallAngle(const FastInterval& t, FastInterval* c, FastInterval* s) {
  const FastInterval h(std::max(-t.lower(), t.upper()));
  const FastInterval h4 = boost::numeric::square(boost::numeric::square(h));
  const double r4 = (h4 / FastInterval(24.0)).upper(), r5 = (h4 * h / FastInterval(120.0)).upper();
  const FastInterval t2 = boost::numeric::square(t);
  *c = FastInterval(1.0) - t2 / FastInterval(2.0) + FastInterval(-r4, r4, true);
  *s = t - t * t2 / FastInterval(6.0) + FastInterval(-r5, r5, true);
}

/// cos and sin of (m + t) from enclosures cm, sm of cos m, sin m and a small offset t.
void AddAngle(const double cm[2], const double sm[2], const FastInterval& t, double c_out[2],
              double s_out[2]) {
  FastInterval ct, st;
  SmallAngle(t, &ct, &st);
  const FastInterval c = FI(cm), s = FI(sm), unit(-1.0, 1.0, true);
  Store(boost::numeric::intersect(c * ct - s * st, unit), c_out);
  Store(boost::numeric::intersect(s * ct + c * st, unit), s_out);
}

/// The cell of a level below the table (level >= kTableLevels), from its tabulated ancestor at
/// level kTableLevels - 1 by the addition theorems (offsets below 4e-4 in lambda): the same
/// contract as MakeCell without its C library calls. N = kCells0 2^level is a power of two, so
/// every offset j / N is exact in double. @pre an UpwardScope is alive.
CellData DeepCell(const std::vector<CellData>& table, int level, long long k) {
  const int shift = level - (kTableLevels - 1);
  const long long ka = k >> shift;
  const CellData& a = table[TableIndex(kTableLevels - 1, ka)];
  const double n = std::ldexp(static_cast<double>(kCells0), level);
  // Offsets from the ancestor's midpoint pi (2 ka + 1) / N_a, in units of pi / N.
  const long long j0 = 2 * k - ((2 * ka + 1) << shift);
  const Interval pi_i = bounds::Pi();
  const FastInterval pi(pi_i.lower(), pi_i.upper(), true);
  const FastInterval cell = pi * FastInterval(static_cast<double>(j0) / n, static_cast<double>(j0 + 2) / n, true);
  const FastInterval mid = pi * FastInterval(static_cast<double>(j0 + 1) / n);
  CellData cd;
  AddAngle(a.cm, a.sm, cell, cd.c, cd.s);
  AddAngle(a.c2m, a.s2m, FastInterval(2.0) * cell, cd.c2, cd.s2);
  AddAngle(a.cm, a.sm, mid, cd.cm, cd.sm);
  AddAngle(a.c2m, a.s2m, FastInterval(2.0) * mid, cd.c2m, cd.s2m);
  cd.hw = (pi / FastInterval(n)).upper();
  return cd;
}

/// The cell (level, k): from the table, or computed into `local`. @pre an UpwardScope is alive.
const CellData& CellAt(const std::vector<CellData>& table, int level, long long k, CellData& local) {
  if (level < kTableLevels) return table[TableIndex(level, k)];
  local = DeepCell(table, level, k);
  return local;
}

template <typename T>
T EvalTrig(const Trig<T>& t, const T& c, const T& s, const T& c2, const T& s2) {
  return t.beta0 + t.b1 * c + t.b2 * s + t.beta3 * c2 + t.beta4 * s2;
}
template <typename T>
T EvalTrigD(const Trig<T>& t, const T& c, const T& s, const T& c2, const T& s2) {
  return t.b2 * c - t.b1 * s + T(2.0) * (t.beta4 * c2 - t.beta3 * s2);
}

struct FastCell {
  int level;
  long long k;
  double lb;
  bool refinable;
};

/// The cell [2 pi k / N, 2 pi (k + 1) / N], N = kCells0 2^level (a power of two, so 2k / N is
/// exact in double). @pre an UpwardScope is alive.
Interval CellLambda(const FastInterval& pi, int level, long long k) {
  const double n = std::ldexp(static_cast<double>(kCells0), level);
  const FastInterval a = pi * FastInterval(static_cast<double>(2 * k) / n);
  const FastInterval b = pi * FastInterval(static_cast<double>(2 * (k + 1)) / n);
  return Interval(a.lower(), b.upper());
}

}  // namespace

LambdaCover EndiProblem::EncloseCover(const IVec& box) const { return CoverImpl(box, nullptr, true); }

LambdaCover EndiProblem::CoverImpl(const IVec& box, std::vector<std::pair<int, long long>>* kept_out,
                                   bool want_cells) const {
  if (box.size() != endi::kNumStates)
    throw std::invalid_argument("endi: box of dimension " + std::to_string(box.size()) + ", expected 5");
  LambdaCover out;
  for (int i = 0; i < box.size(); ++i) {
    if (bounds::IsEmpty(box[i]) || !bounds::IsFinite(box[i])) {
      out.L = Interval::empty();
      return out;
    }
  }
  const std::vector<CellData>& table = CellTable();
  // Candidate minimiser at the box midpoint; its cos/sin enclosed before the upward scope.
  endi::State<double> xm;
  // Any point of the box will do (it is a candidate, not a bound); no rounding-mode switch.
  for (int i = 0; i < endi::kNumStates; ++i)
    xm[i] = std::clamp(0.5 * box[i].lower() + 0.5 * box[i].upper(), box[i].lower(), box[i].upper());
  const EndiMinimum mm = MinimizeEndiG(xm, false);
  const double lstar = mm.minimizers.empty() ? 0.0 : mm.minimizers.front();
  const Interval cstar_i = cos(Interval(lstar)), sstar_i = sin(Interval(lstar));

  std::vector<FastCell> current, next, done;
  double ub = kInf;
  bool failed = false;
  {
    bounds::UpwardScope scope;
    endi::State<FastInterval> X;
    for (int i = 0; i < endi::kNumStates; ++i) X[i] = bounds::ToFast(box[i]);
    const endi::Coefficients<FastInterval> k = endi::CalcCoefficients(X);
    const Trig<FastInterval> t = CalcTrig(k);
    const FastInterval cstar = bounds::ToFast(cstar_i), sstar = bounds::ToFast(sstar_i);
    // Centered form in x about xm: G(x; l) in G(xm; l) + grad_x G(X; l) . (X - xm).
    endi::State<FastInterval> XM, dX;
    for (int i = 0; i < endi::kNumStates; ++i) {
      XM[i] = FastInterval(xm[i]);
      dX[i] = X[i] - XM[i];
    }
    const Trig<FastInterval> tm = CalcTrig(endi::CalcCoefficients(XM));
    const auto centered_x = [&](const FastInterval& c, const FastInterval& s) {
      const auto g = endi::GradXG(X, c, s);
      FastInterval r(0.0);
      for (int j = 0; j < endi::kNumStates; ++j) r += g[j] * dX[j];
      return r;
    };
    const FastInterval c2star = cstar * cstar - sstar * sstar, s2star = FastInterval(2.0) * cstar * sstar;
    ub = endi::EvalCoefficients(k, cstar, sstar).upper();
    ub = std::min(ub, (EvalTrig(tm, cstar, sstar, c2star, s2star) + centered_x(cstar, sstar)).upper());

    const auto evaluate = [&](int level, long long idx) {
      CellData local;
      const CellData* cd = &CellAt(table, level, idx, local);
      const FastInterval gn = EvalTrig(t, FI(cd->c), FI(cd->s), FI(cd->c2), FI(cd->s2));
      if (gn.lower() > ub) return FastCell{level, idx, gn.lower(), false};
      const FastInterval gm = EvalTrig(t, FI(cd->cm), FI(cd->sm), FI(cd->c2m), FI(cd->s2m));
      const FastInterval dg = EvalTrigD(t, FI(cd->c), FI(cd->s), FI(cd->c2), FI(cd->s2));
      const FastInterval mv = gm + dg * FastInterval(-cd->hw, cd->hw, true);
      FastCell fc{level, idx, std::max(gn.lower(), mv.lower()), false};
      if (std::isnan(gn.lower()) || std::isnan(gm.upper()) || std::isnan(fc.lb)) failed = true;
      ub = std::min(ub, gm.upper());
      const double slack = gm.lower() - fc.lb;
      fc.refinable = slack > 0.25 * (gm.upper() - gm.lower()) + 1e-15 * (1.0 + std::abs(gm.lower()));
      return fc;
    };
    for (long long i = 0; i < kCells0; ++i) current.push_back(evaluate(0, i));
    int evaluations = kCells0;
    const int budget = min_type_options().max_evaluations;
    while (!current.empty() && !failed) {
      next.clear();
      for (const FastCell& c : current) {
        if (c.lb > ub) continue;
        if (!c.refinable || c.level >= kMaxLevel || evaluations >= budget) {
          done.push_back(c);
          continue;
        }
        next.push_back(evaluate(c.level + 1, 2 * c.k));
        next.push_back(evaluate(c.level + 1, 2 * c.k + 1));
        evaluations += 2;
      }
      current.swap(next);
    }
    // Second stage on the surviving cells: mean-value form in x and lambda about (xm, lambda_m):
    // G(x; l) in G(xm; l_m) + grad_x G(X; cell) . (X - xm) + dG/dl(xm; cell) [-hw, hw].
    if (!failed) {
      for (FastCell& c : done) {
        if (c.lb > ub) continue;
        CellData local;
        const CellData* cd = &CellAt(table, c.level, c.k, local);
        const FastInterval gm = EvalTrig(tm, FI(cd->cm), FI(cd->sm), FI(cd->c2m), FI(cd->s2m));
        const FastInterval dl = EvalTrigD(tm, FI(cd->c), FI(cd->s), FI(cd->c2), FI(cd->s2));
        const FastInterval lbc = gm + centered_x(FI(cd->c), FI(cd->s)) + dl * FastInterval(-cd->hw, cd->hw, true);
        if (std::isnan(lbc.lower())) {
          failed = true;
          break;
        }
        c.lb = std::max(c.lb, lbc.lower());
      }
    }
  }
  if (failed || std::isnan(ub)) {
    out.L = Interval::empty();
    return out;
  }
  double lo = kInf;
  std::vector<std::pair<int, long long>> kept;
  for (const FastCell& c : done) {
    if (c.lb > ub) continue;
    lo = std::min(lo, c.lb);
    kept.emplace_back(c.level, c.k);
  }
  // Sort by cell start (k / 2^level).
  std::sort(kept.begin(), kept.end(), [](const auto& p, const auto& q) {
    return std::ldexp(static_cast<double>(p.second), -p.first) < std::ldexp(static_cast<double>(q.second), -q.first);
  });
  if (want_cells) {
    bounds::UpwardScope scope;
    const Interval pi_i = bounds::Pi();
    const FastInterval pi(pi_i.lower(), pi_i.upper(), true);
    out.cells.reserve(kept.size());
    for (const auto& [level, idx] : kept) out.cells.push_back(CellLambda(pi, level, idx));
  }
  if (kept_out != nullptr) *kept_out = kept;
  out.L = Interval(lo, ub);
  return out;
}

std::array<std::array<double, 2>, 8> EndiLambdaCellForTest(int level, long long k) {
  const std::vector<CellData>& table = CellTable();
  bounds::UpwardScope scope;
  CellData local;
  const CellData& cd = CellAt(table, level, k, local);
  const double* parts[8] = {cd.c, cd.s, cd.c2, cd.s2, cd.cm, cd.sm, cd.c2m, cd.s2m};
  std::array<std::array<double, 2>, 8> out;
  for (int i = 0; i < 8; ++i) out[i] = {parts[i][0], parts[i][1]};
  return out;
}

Interval EndiProblem::EncloseL(const IVec& box) const { return CoverImpl(box, nullptr, false).L; }

std::vector<IVec> EndiProblem::EncloseGradients(const IVec& box) const {
  std::vector<std::pair<int, long long>> kept;
  const LambdaCover cover = CoverImpl(box, &kept, true);
  std::vector<IVec> out;
  if (bounds::IsEmpty(cover.L)) return out;
  const std::vector<CellData>& table = CellTable();
  std::vector<std::array<double, 10>> per_cell;  // (lo, hi) of the 5 components
  {
    bounds::UpwardScope scope;
    endi::State<FastInterval> X;
    for (int i = 0; i < 5; ++i) X[i] = bounds::ToFast(box[i]);
    for (const auto& [level, idx] : kept) {
      CellData local;
      const CellData& cd = CellAt(table, level, idx, local);
      const auto g = endi::GradXG(X, FI(cd.c), FI(cd.s));
      std::array<double, 10> r;
      for (int i = 0; i < 5; ++i) { r[2 * i] = g[i].lower(); r[2 * i + 1] = g[i].upper(); }
      per_cell.push_back(r);
    }
  }
  // One gradient box per run of adjacent cells (hull of the per-cell enclosures). A NaN end (an
  // empty enclosure) stays NaN, and the component is then empty: never dropped from the hull.
  const double gap = 1e-12;
  const auto nan_or = [](double a, double b, double v) {
    return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN() : v;
  };
  for (std::size_t i = 0; i < per_cell.size();) {
    std::array<double, 10> h = per_cell[i];
    std::size_t j = i + 1;
    while (j < per_cell.size() && cover.cells[j].lower() <= cover.cells[j - 1].upper() + gap) {
      for (int e = 0; e < 10; ++e) {
        const double a = h[e], b = per_cell[j][e];
        h[e] = nan_or(a, b, e % 2 == 0 ? std::min(a, b) : std::max(a, b));
      }
      ++j;
    }
    IVec g(5);
    for (int r = 0; r < 5; ++r) {
      const double lo = h[2 * r], hi = h[2 * r + 1];
      g[r] = std::isnan(lo) || std::isnan(hi) ? Interval::empty() : Interval(lo, hi);
    }
    out.push_back(g);
    i = j;
  }
  return out;
}

Interval EndiProblem::EncloseDini(const IVec& box, const IVec& ubox) const {
  std::vector<std::pair<int, long long>> kept;
  const LambdaCover cover = CoverImpl(box, &kept, false);
  if (bounds::IsEmpty(cover.L) || kept.empty() || ubox.size() != 2) return Interval::empty();
  const std::vector<CellData>& table = CellTable();
  double lo = kInf, hi = -kInf;
  {
    bounds::UpwardScope scope;
    endi::State<FastInterval> X;
    for (int i = 0; i < 5; ++i) X[i] = bounds::ToFast(box[i]);
    const auto f = endi::Dynamics<FastInterval>(X, {bounds::ToFast(ubox[0]), bounds::ToFast(ubox[1])});
    for (const auto& [level, idx] : kept) {
      CellData local;
      const CellData& cd = CellAt(table, level, idx, local);
      const auto g = endi::GradXG(X, FI(cd.c), FI(cd.s));
      FastInterval d(0.0);
      for (int i = 0; i < 5; ++i) d += g[i] * f[i];
      if (std::isnan(d.lower()) || std::isnan(d.upper())) {
        lo = hi = std::numeric_limits<double>::quiet_NaN();
        break;
      }
      lo = std::min(lo, d.lower());
      hi = std::max(hi, d.upper());
    }
  }
  if (std::isnan(lo)) return Interval::empty();
  return Interval(lo, hi);
}

// ---- the rest of the Problem interface ------------------------------------------------------------

std::string EndiProblem::description() const {
  return "ENDI (extended nonholonomic double integrator, docs/theory.md 6.1): x = (phi1, phi2, phi3, eta1, "
         "eta2), u in U = [-1,1]^2; phi1' = eta1, phi2' = eta2, phi3' = phi1 eta2 - eta1 phi2, "
         "eta1' = u1, eta2' = u2. CLF (docs/theory.md 6.2): L(x) = min over lambda in [0, 2pi) of "
         "G(x; lambda) = FTilde(phi; lambda) + 1/2 |eta - kappa(phi; lambda)|^2, FTilde = phi1^2 + "
         "phi2^2 + 2 phi3^2 - 2 phi3 (phi1 cos lambda + phi2 sin lambda), kappa1 = -2 phi1 + 2 phi3 c + "
         "4 phi2 phi3 - 2 phi1 phi2 c - 2 phi2^2 s, kappa2 = -2 phi2 + 2 phi3 s - 4 phi1 phi3 + 2 phi1^2 c "
         "+ 2 phi1 phi2 s (c = cos lambda, s = sin lambda).";
}

bounds::ProblemDefaults EndiProblem::defaults() const {
  bounds::ProblemDefaults d;
  d.S = 1.1445523142259597;  // sqrt(1.31) = |(-1, 0.5, 0.2, 0.1, 0.1)|
  d.s = 0.4;
  d.delta = 0.25;
  d.r = 0.1;
  d.alpha = 0.1;
  return d;
}

Vec EndiProblem::F(const Vec& x, const Vec& u) const {
  const auto f = endi::Dynamics<double>(ToState(x), {u[0], u[1]});
  return Eigen::Map<const Vec>(f.data(), 5);
}

IVec EndiProblem::F(const IVec& x, const IVec& u) const {
  const auto f = endi::Dynamics<Interval>({x[0], x[1], x[2], x[3], x[4]}, {u[0], u[1]});
  IVec r(5);
  for (int i = 0; i < 5; ++i) r[i] = f[i];
  return r;
}

bounds::IMat EndiProblem::JacobianFx(const IVec& x, const IVec&) const {
  bounds::IMat J = bounds::IMat::Constant(5, 5, Interval(0.0));
  J(0, 3) = Interval(1.0);
  J(1, 4) = Interval(1.0);
  J(2, 0) = x[4];
  J(2, 1) = -x[3];
  J(2, 3) = -x[1];
  J(2, 4) = x[0];
  return J;
}

bounds::Mat EndiProblem::InputMatrix(const Vec&) const {
  bounds::Mat B = bounds::Mat::Zero(5, 2);
  B(3, 0) = 1.0;
  B(4, 1) = 1.0;
  return B;
}

bounds::ClfPoint EndiProblem::EvalL(const Vec& x) const {
  const endi::State<double> s = ToState(x);
  const EndiMinimum mm = MinimizeEndiG(s, true, min_type_options().value_rel_tol,
                                       min_type_options().representatives);
  bounds::ClfPoint p;
  p.value = mm.value;
  p.lambda_minimizers = mm.minimizers;
  for (double l : mm.minimizers) p.active_gradients.push_back(EvalGradXG(x, l));
  return p;
}

double EndiProblem::L(const Vec& x) const { return MinimizeEndiG(ToState(x), false).value; }

Vec EndiProblem::Flow(const Vec& x, const Vec& u, const Vec& q, double t) const {
  endi::State<double> qs{0, 0, 0, 0, 0};
  if (q.size() == 5) qs = ToState(q);
  const auto r = endi::ExactFlow<double>(ToState(x), {u[0], u[1]}, qs, t);
  return Eigen::Map<const Vec>(r.data(), 5);
}

IVec EndiProblem::EncloseFlow(const IVec& x, const IVec& u, const IVec& q, const Interval& t) const {
  if (x.size() != 5 || u.size() != 2 || (q.size() != 0 && q.size() != 5))
    throw std::invalid_argument("endi: EncloseFlow takes x of size 5, u of size 2 and q of size 0 or 5");
  endi::State<Interval> qs{Interval(0.0), Interval(0.0), Interval(0.0), Interval(0.0), Interval(0.0)};
  if (q.size() == 5) qs = {q[0], q[1], q[2], q[3], q[4]};
  const auto r = endi::ExactFlow<Interval>({x[0], x[1], x[2], x[3], x[4]}, {u[0], u[1]}, qs, t);
  IVec out(5);
  for (int i = 0; i < 5; ++i) out[i] = r[i];
  return out;
}

Interval EndiProblem::lambda_range() const {
  return Interval(0.0, (Interval(2.0) * bounds::Pi()).upper());
}

Interval EndiProblem::lambda_inner_range() const {
  return Interval(0.0, (Interval(2.0) * bounds::Pi()).lower());
}

double EndiProblem::EvalG(const Vec& x, double lambda) const {
  return endi::G(ToState(x), std::cos(lambda), std::sin(lambda));
}

Vec EndiProblem::EvalGradXG(const Vec& x, double lambda) const {
  const auto g = endi::GradXG(ToState(x), std::cos(lambda), std::sin(lambda));
  return Eigen::Map<const Vec>(g.data(), 5);
}

double EndiProblem::EvalDGDLambda(const Vec& x, double lambda) const {
  return endi::DGDLambda(ToState(x), std::cos(lambda), std::sin(lambda));
}

Interval EndiProblem::EncloseG(const IVec& box, const Interval& lambda) const {
  const endi::State<Interval> X{box[0], box[1], box[2], box[3], box[4]};
  return endi::G(X, cos(lambda), sin(lambda));
}

IVec EndiProblem::EncloseGradXG(const IVec& box, const Interval& lambda) const {
  const endi::State<Interval> X{box[0], box[1], box[2], box[3], box[4]};
  const auto g = endi::GradXG(X, cos(lambda), sin(lambda));
  IVec r(5);
  for (int i = 0; i < 5; ++i) r[i] = g[i];
  return r;
}

Interval EndiProblem::EncloseDGDLambda(const IVec& box, const Interval& lambda) const {
  const endi::State<Interval> X{box[0], box[1], box[2], box[3], box[4]};
  return endi::DGDLambda(X, cos(lambda), sin(lambda));
}

}  // namespace fbv::clf

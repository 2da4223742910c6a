#include "bounds/constructions/local/local_construction.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <limits>
#include <sstream>

#include "bounds/branch_and_bound.h"
#include "bounds/numeric.h"

namespace fbv::bounds::local {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();


/// Upper end of max over the gradient boxes of <g, d> (NaN when some product is not enclosed).
double SupDot(const std::vector<IVec>& grads, const IVec& d) {
  if (grads.empty()) return std::numeric_limits<double>::quiet_NaN();
  double best = -kInf;
  for (const IVec& g : grads) {
    Interval acc(0.0);
    for (int i = 0; i < d.size(); ++i) acc += g[i] * d[i];
    if (!IsFinite(acc)) return std::numeric_limits<double>::quiet_NaN();
    best = std::max(best, acc.upper());
  }
  return best;
}

/// Lower end of min over the gradient boxes of <g, d>.
double InfDot(const std::vector<IVec>& grads, const IVec& d) {
  if (grads.empty()) return std::numeric_limits<double>::quiet_NaN();
  double best = kInf;
  for (const IVec& g : grads) {
    Interval acc(0.0);
    for (int i = 0; i < d.size(); ++i) acc += g[i] * d[i];
    if (!IsFinite(acc)) return std::numeric_limits<double>::quiet_NaN();
    best = std::min(best, acc.lower());
  }
  return best;
}

/// Enclosure [lo, hi] of L(x(delta)) - L(x) over x in Y (the period enclosed by fe): Lebourg's
/// mean-value form max/min over the Clarke-gradient boxes of L over hull(Y, endpoint) of <g, D>,
/// intersected, for a CLF with a Hessian enclosure, with the second-order form
/// <grad L(Y), D> + 1/2 D^T H(hull) D. NaN ends when not enclosed.
Interval Decrement(const Problem& p, const IVec& Y, const flow::FlowEnclosure& fe) {
  const IVec H = flow::HullOf(Y, fe.endpoint);
  const std::vector<IVec> g = p.EncloseGradients(H);
  const double lo = InfDot(g, fe.displacement), hi = SupDot(g, fe.displacement);
  if (!(std::isfinite(lo) && std::isfinite(hi))) return Interval::empty();
  Interval dec(lo, hi, true);
  if (const auto hess = p.EncloseHessian(H)) {
    const std::vector<IVec> gY = p.EncloseGradients(Y);
    if (gY.size() == 1) {
      const IVec& d = fe.displacement;
      Interval acc(0.0);
      for (int i = 0; i < d.size(); ++i) acc += gY[0][i] * d[i];
      for (int i = 0; i < d.size(); ++i)
        for (int j = 0; j < d.size(); ++j) acc += Interval(0.5) * (*hess)(i, j) * d[i] * d[j];
      if (IsFinite(acc)) dec = flow::Meet(dec, acc);
    }
  }
  return dec;
}

std::pair<IVec, IVec> Bisect(const IVec& b) {
  int k = 0;
  for (int i = 1; i < b.size(); ++i)
    if (Width(b[i]) > Width(b[k])) k = i;
  const double m = Mid(b[k]);
  IVec l = b, r = b;
  l[k] = Interval(b[k].lower(), m, true);
  r[k] = Interval(m, b[k].upper(), true);
  return {l, r};
}

/// Nominal flow (q = 0) in double by RK4 with `steps` steps (candidates only).
Vec Rk4(const Problem& p, const Vec& x0, const Vec& u, double delta, int steps) {
  Vec x = x0;
  const double h = delta / steps;
  for (int i = 0; i < steps; ++i) {
    const Vec k1 = p.F(x, u), k2 = p.F(x + 0.5 * h * k1, u), k3 = p.F(x + 0.5 * h * k2, u),
              k4 = p.F(x + h * k3, u);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

/// Candidate inputs at xhat: a grid over U, then a pattern search from the best point; the best
/// `count` distinct inputs by predicted L(Phi_delta(xhat, u)), best first.
std::vector<Vec> Candidates(const Problem& p, const Vec& xhat, double delta, int count) {
  const auto& U = p.input_box();
  const int m = static_cast<int>(U.size());
  const int G = m == 1 ? 21 : (m == 2 ? 9 : 5);
  const int steps = std::max(4, static_cast<int>(std::ceil(delta / 0.05)));
  auto value = [&](const Vec& u) {
    const double v = p.L(Rk4(p, xhat, u, delta, steps));
    return std::isfinite(v) ? v : kInf;
  };
  std::vector<std::pair<double, Vec>> grid;
  long total = 1;
  for (int j = 0; j < m; ++j) total *= G;
  for (long idx = 0; idx < total; ++idx) {
    Vec u(m);
    long r = idx;
    for (int j = 0; j < m; ++j) {
      const int k = static_cast<int>(r % G);
      r /= G;
      u[j] = U[j].lower() + (U[j].upper() - U[j].lower()) * k / (G - 1);
    }
    grid.emplace_back(value(u), u);
  }
  std::stable_sort(grid.begin(), grid.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  // Pattern search from the best grid point.
  Vec best = grid.front().second;
  double fbest = grid.front().first;
  Vec step(m);
  for (int j = 0; j < m; ++j) step[j] = (U[j].upper() - U[j].lower()) / (G - 1) / 2;
  for (int it = 0; it < 12; ++it) {
    bool moved = false;
    for (int j = 0; j < m; ++j)
      for (double sgn : {-1.0, 1.0}) {
        Vec t = best;
        t[j] = std::clamp(t[j] + sgn * step[j], U[j].lower(), U[j].upper());
        const double ft = value(t);
        if (ft < fbest) {
          fbest = ft;
          best = t;
          moved = true;
        }
      }
    if (!moved) step *= 0.5;
  }
  std::vector<Vec> out = {best};
  for (const auto& [v, u] : grid) {
    if (static_cast<int>(out.size()) >= count) break;
    bool distinct = true;
    for (const Vec& o : out)
      if ((o - u).lpNorm<Eigen::Infinity>() < 1e-12) distinct = false;
    if (distinct) out.push_back(u);
  }
  return out;
}

/// Fixed data of one certification attempt.
struct Setup {
  const Problem* p = nullptr;
  const LocalOptions* o = nullptr;
  IVec D;               // domain box
  double c = 0.0, ell = 0.0, ell_s = 0.0;
  double min_width = 0.0;
  double tail_goal = 0.0;  // ell + Delta is kept <= this (cells are refined until it holds)
  double Lb = 0.0;      // certified lower bound of L on the boundary of D
  double R = 0.0;
};

/// Result of checking one (cell, input) pair over the cell's states.
struct StateCheck {
  bool pass = false;
  double gamma = kInf;        // least -decrement on band sub-boxes
  double core_sup = -kInf;    // largest sup L(x(delta)) on core sub-boxes
  double dt = 0.0;            // largest inter-sample overshoot
  std::vector<std::pair<double, double>> low;  // (lower L of Y, sup_t L(x(t))) for L(Y) <= ell_s
  long boxes = 0;
  IVec failing;               // the sub-box that failed
};

StateCheck CheckStates(const Setup& s, const IVec& states, const Vec& u) {
  const Problem& p = *s.p;
  const LocalOptions& o = *s.o;
  StateCheck r;
  const IVec ui = PointBox(u);
  std::vector<IVec> stack = {states};
  while (!stack.empty()) {
    const IVec Y = stack.back();
    stack.pop_back();
    ++r.boxes;
    const Interval LY = p.EncloseL(Y);
    if (IsFinite(LY) && LY.lower() > s.c) continue;  // certainly outside Omega_c: not a sample state
    bool ok = false;
    double gamma = kInf, core = -kInf, dt = 0.0, sup_t = kInf;
    const flow::FlowEnclosure fe = flow::EncloseFlow(p, Y, ui, o.delta, o.qbar, o.flow);
    if (fe.ok && IsFinite(LY)) {
      const Interval dec = Decrement(p, Y, fe);
      const double decU = IsFinite(dec) ? dec.upper() : std::numeric_limits<double>::quiet_NaN();
      // Inter-sample overshoot per piece: sup_t L(x(t)) - L(x) <= sup <Clarke gradients over P_i,
      // x(t) - x(0) on piece i> (Lebourg; P_i contains x(0) only for i = 0, so the segment from
      // x(0) to x(t) is covered by hull(Y, P_i)); and sup_t L(x(t)) <= sup L(P_i).
      double dtU = -kInf, supLP = -kInf;
      for (size_t i = 0; i < fe.piece_apriori.size(); ++i) {
        const IVec Hi = flow::HullOf(Y, fe.piece_apriori[i]);
        dtU = std::max(dtU, SupDot(p.EncloseGradients(Hi), fe.piece_excursion[i]));
        const Interval LPi = p.EncloseL(fe.piece_apriori[i]);
        supLP = std::max(supLP, IsFinite(LPi) ? LPi.upper() : kInf);
      }
      if (fe.piece_apriori.empty()) {
        dtU = SupDot(p.EncloseGradients(fe.apriori), fe.excursion);
        const Interval LP = p.EncloseL(fe.apriori);
        supLP = IsFinite(LP) ? LP.upper() : kInf;
      }
      const bool band = LY.upper() >= s.ell;
      const bool corepart = LY.lower() <= s.ell;
      ok = std::isfinite(decU) && std::isfinite(dtU);
      if (ok && band) {
        ok = decU < 0.0;
        gamma = -decU;
        // A box across the level ell is split while the budget allows: its decrement bound is
        // set by its states near the core, which the band does not need.
        if (ok && corepart && r.boxes + static_cast<long>(stack.size()) + 2 <= o.max_state_boxes / 2 &&
            flow::MaxWidth(Y) > 1e-12) {
          auto [a, b] = Bisect(Y);
          stack.push_back(b);
          stack.push_back(a);
          continue;
        }
      }
      if (ok && corepart) {
        const Interval Lend = p.EncloseL(fe.endpoint);
        core = LY.upper() + decU;
        if (IsFinite(Lend)) core = std::min(core, Lend.upper());
      }
      if (ok && corepart) ok = core <= s.tail_goal;
      if (ok) {
        dt = std::max(0.0, dtU);
        sup_t = std::min(LY.upper() + dt, supLP);
        // Target (S5) locally: states that can be samples after the band must stay below ell_s.
        if (LY.lower() <= s.tail_goal) ok = sup_t < s.ell_s;
      }
    }
    if (ok) {
      r.gamma = std::min(r.gamma, gamma);
      r.core_sup = std::max(r.core_sup, core);
      r.dt = std::max(r.dt, dt);
      if (LY.lower() <= s.ell_s) r.low.emplace_back(LY.lower(), sup_t);
      continue;
    }
    if (r.boxes + static_cast<long>(stack.size()) + 2 > o.max_state_boxes) {
      r.failing = Y;
      return r;
    }
    auto [a, b] = Bisect(Y);
    stack.push_back(b);
    stack.push_back(a);
  }
  r.pass = true;
  return r;
}

/// True when a state of Y is certainly in the band and every input of U gives
/// L(x(delta)) - L(x) >= 0 with e = q = 0 (enclosed over sub-boxes of U); writes the state.
bool Refute(const Setup& s, const std::vector<Vec>& points, const std::vector<Vec>& inputs, Vec* witness,
            Interval* Lw) {
  const Problem& p = *s.p;
  for (const Vec& x : points) {
    const IVec X = PointBox(x);
    const Interval L = p.EncloseL(X);
    if (!(IsFinite(L) && L.lower() >= s.ell && L.upper() <= s.c)) continue;
    // Quick filter: an input that certainly decreases L at x rules the refutation out.
    bool decreasing = false;
    for (const Vec& u : inputs) {
      const flow::FlowEnclosure fe = flow::EncloseFlow(p, X, PointBox(u), s.o->delta, Interval(0.0), s.o->flow);
      if (fe.ok && CertainlyNegative(Decrement(p, X, fe))) decreasing = true;
    }
    if (decreasing) continue;
    IVec U(p.m());
    for (int j = 0; j < p.m(); ++j) U[j] = p.input_box()[j];
    std::vector<IVec> stack = {U};
    long used = 0;
    bool all = true;
    while (!stack.empty() && all) {
      const IVec Ub = stack.back();
      stack.pop_back();
      ++used;
      const flow::FlowEnclosure fe = flow::EncloseFlow(p, X, Ub, s.o->delta, Interval(0.0), s.o->flow);
      double decL = std::numeric_limits<double>::quiet_NaN();
      if (fe.ok) {
        const Interval dec = Decrement(p, X, fe);
        if (IsFinite(dec)) decL = dec.lower();
      }
      if (std::isfinite(decL) && decL >= 0.0) continue;
      if (used + static_cast<long>(stack.size()) + 2 > s.o->refute_boxes || flow::MaxWidth(Ub) < 1e-9) {
        all = false;
        break;
      }
      auto [a, b] = Bisect(Ub);
      stack.push_back(b);
      stack.push_back(a);
    }
    if (all) {
      *witness = x;
      *Lw = L;
      return true;
    }
  }
  return false;
}

/// Outcome of one cell.
struct CellOutcome {
  enum Kind { kIrrelevant, kPass, kSplit, kFail, kRefuted } kind = kFail;
  Vec u;
  StateCheck check;
  IVec failing;
  Vec witness;
  Interval witness_L;
};

CellOutcome CheckCell(const Setup& s, const IVec& cell) {
  const Problem& p = *s.p;
  const LocalOptions& o = *s.o;
  CellOutcome out;
  const IVec states = flow::Meet(cell + flow::BallBox(p.n(), o.ebar), s.D);
  for (int i = 0; i < states.size(); ++i)
    if (IsEmpty(states[i])) {
      out.kind = CellOutcome::kIrrelevant;
      return out;
    }
  const Interval L = p.EncloseL(states);
  if (IsFinite(L) && L.lower() > s.c) {
    out.kind = CellOutcome::kIrrelevant;
    return out;
  }
  const Vec centre = flow::MidPoint(cell);
  long boxes = 0;
  const std::vector<Vec> candidates = Candidates(p, centre, Mid(o.delta), o.candidates);
  std::vector<Vec> points;
  for (const Vec& u : candidates) {
    StateCheck r = CheckStates(s, states, u);
    boxes += r.boxes;
    if (r.pass) {
      r.boxes = boxes;
      out.kind = CellOutcome::kPass;
      out.u = u;
      out.check = std::move(r);
      return out;
    }
    out.failing = r.failing;
    if (r.failing.size()) points.push_back(flow::MidPoint(r.failing));
  }
  out.check.boxes = boxes;
  points.push_back(centre);
  if (Refute(s, points, candidates, &out.witness, &out.witness_L)) {
    out.kind = CellOutcome::kRefuted;
    return out;
  }
  out.kind = flow::MaxWidth(cell) <= s.min_width ? CellOutcome::kFail : CellOutcome::kSplit;
  return out;
}

Finding Less(const std::string& check, double lhs, double rhs, const std::string& reason,
             const std::string& detail) {
  return CheckLessEq(check, Interval(lhs), Interval(rhs), reason, detail);
}

std::string Num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

Quantity Q(const std::string& name, double lo, double hi, RigorousSide side, const std::string& note) {
  Quantity q;
  q.name = name;
  q.enclosure = std::isfinite(lo) && std::isfinite(hi) && lo <= hi ? Interval(lo, hi, true) : Interval::empty();
  q.side = side;
  q.stop = "converged";
  q.stopped_by = BudgetStop::kConverged;
  q.note = note;
  return q;
}

/// The certification for one ell.
LocalResult RunWithEll(const Setup& s, LocalResult base) {
  const Problem& p = *s.p;
  const LocalOptions& o = *s.o;
  LocalResult res = std::move(base);
  res.ell = s.ell;
  ConstructionResult& cr = res.result;
  std::vector<IVec> pending = {s.D + flow::BallBox(p.n(), o.ebar)};
  double gamma = kInf, core = -kInf, dt = 0.0;
  std::vector<std::pair<double, double>> low;
  tbb::task_arena arena(o.parallel ? tbb::task_arena::automatic : 1);
  while (!pending.empty()) {
    if (res.cells_checked + static_cast<long>(pending.size()) > o.max_cells) {
      cr.certificate.verdict = Verdict::kInconclusive;
      cr.certificate.reason = "box-budget";
      cr.budget.stopped_by = BudgetStop::kBoxes;
      cr.certificate.findings.push_back(Finding{"S2 band decrease", Verdict::kInconclusive, Interval::empty(), std::nullopt,
                                                "box-budget",
                                                "the cell budget (" + std::to_string(o.max_cells) +
                                                    " cell checks) ended before every cell was certified"});
      return res;
    }
    std::vector<CellOutcome> outcomes(pending.size());
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, pending.size()), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) outcomes[i] = CheckCell(s, pending[i]);
      });
    });
    res.cells_checked += static_cast<long>(pending.size());
    std::vector<IVec> next;
    for (size_t i = 0; i < pending.size(); ++i) {
      CellOutcome& oc = outcomes[i];
      res.state_boxes += oc.check.boxes;
      switch (oc.kind) {
        case CellOutcome::kIrrelevant:
          break;
        case CellOutcome::kPass:
          res.table.cells.push_back(TableCell{pending[i], oc.u});
          gamma = std::min(gamma, oc.check.gamma);
          core = std::max(core, oc.check.core_sup);
          dt = std::max(dt, oc.check.dt);
          low.insert(low.end(), oc.check.low.begin(), oc.check.low.end());
          break;
        case CellOutcome::kSplit: {
          auto [a, b] = Bisect(pending[i]);
          next.push_back(a);
          next.push_back(b);
          break;
        }
        case CellOutcome::kRefuted:
        case CellOutcome::kFail: {
          res.failing_cell = pending[i];
          const IVec& Y = oc.failing.size() ? oc.failing : pending[i];
          res.failing_L = p.EncloseL(Y);
          const Vec w = oc.witness;
          const Interval Lw = oc.witness_L;
          if (oc.kind == CellOutcome::kRefuted) {
            cr.certificate.verdict = Verdict::kRefuted;
            cr.certificate.reason = "one-step-increase";
            Counterexample ce;
            ce.violation.x = w;
            ce.violation.L = Lw;
            ce.violation.norm = w.norm();
            ce.violation.min_dini = Interval::empty();
            ce.violation.why_in_annulus =
                "L(x) is certainly in the band [ell, c] = [" + Num(s.ell) + ", " + Num(s.c) + "]";
            ce.in_band = true;
            ce.refutes = "every controller for this delta: every input of U gives L(x(delta)) >= L(x) "
                         "from this state (e = q = 0), so (S2) of docs/theory.md 10.1 fails";
            cr.counterexample = ce;
            cr.certificate.findings.push_back(Finding{"S2 band decrease", Verdict::kRefuted, Interval::empty(), w,
                                                      "one-step-increase",
                                                      "no input decreases L over one period at the witness"});
          } else {
            cr.certificate.verdict = Verdict::kInconclusive;
            cr.certificate.reason = "local-cell-failed";
            std::ostringstream d;
            d << "a cell of width " << flow::MaxWidth(pending[i]) << " (minimum " << s.min_width
              << ") has no certified input; L on its failing states in [" << res.failing_L->lower() << ", "
              << res.failing_L->upper() << "]";
            cr.certificate.findings.push_back(Finding{"S2 band decrease", Verdict::kInconclusive, Interval::empty(),
                                                      std::nullopt, "local-cell-failed", d.str()});
          }
          return res;
        }
      }
    }
    pending = std::move(next);
  }
  res.gamma = gamma;
  res.Delta = std::max(0.0, core - s.ell);
  res.Delta_t = dt;
  double target = -kInf;
  const double tail = s.ell + res.Delta;
  for (const auto& [lo, sup_t] : low)
    if (lo <= tail) target = std::max(target, sup_t);
  res.target_sup = target;
  std::vector<Finding> f = cr.certificate.findings;  // S1 and the domain, from the caller
  f.push_back(Less("S2 band decrease", 0.0, std::isfinite(gamma) ? gamma : -1.0, "hypothesis-unmet:S2",
                   "L(x(delta)) - L(x) <= -gamma on the band, gamma = " + Num(gamma) + " (docs/theory.md 10.1)"));
  f.push_back(Less("S3 core overshoot", tail, s.c, "hypothesis-unmet:S3",
                   "ell + Delta = " + Num(tail) + " <= c = " + Num(s.c)));
  f.push_back(Less("S4 inter-sample overshoot in D", s.c + dt, std::nextafter(s.Lb, -kInf), "hypothesis-unmet:S4",
                   "c + Delta_t = " + Num(s.c + dt) + " < inf of L on the boundary of D = " + Num(s.Lb) +
                       " (trajectories cannot leave D = [-R, R]^n, R = " + Num(s.R) + ")"));
  f.push_back(Less("S5 target", target, std::nextafter(s.ell_s, -kInf), "hypothesis-unmet:S5",
                   "sup L between samples from Omega_{ell+Delta} = " + Num(target) + " < ell_s = " + Num(s.ell_s)));
  cr.certificate = Combine(f);
  return res;
}

}  // namespace

std::optional<Vec> InputTable::Lookup(const Vec& xhat) const {
  for (const TableCell& c : cells) {
    bool in = true;
    for (int i = 0; i < xhat.size() && in; ++i)
      in = xhat[i] >= c.box[i].lower() && xhat[i] <= c.box[i].upper();
    if (in) return c.u;
  }
  return std::nullopt;
}

std::string InputTable::ToJson() const {
  std::ostringstream o;
  o << "{\"format\": \"fbv-input-table\", \"version\": 1, \"problem\": \"" << problem << "\", \"n\": " << n
    << ", \"m\": " << m << ", \"delta\": " << Num(delta) << ", \"ebar\": " << Num(ebar) << ", \"qbar\": " << Num(qbar)
    << ",\n \"rule\": \"u = the input of the first cell whose closed box contains the measurement\",\n \"cells\": [";
  for (size_t k = 0; k < cells.size(); ++k) {
    o << (k ? ",\n  " : "\n  ") << "{\"box\": [";
    for (int i = 0; i < cells[k].box.size(); ++i)
      o << (i ? ", " : "") << "[" << Num(cells[k].box[i].lower()) << ", " << Num(cells[k].box[i].upper()) << "]";
    o << "], \"u\": [";
    for (int j = 0; j < cells[k].u.size(); ++j) o << (j ? ", " : "") << Num(cells[k].u[j]);
    o << "]}";
  }
  o << "\n]}\n";
  return o.str();
}

LocalResult CertifyLocal(const Problem& p, const LocalOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = p.n();
  LocalResult res;
  ConstructionResult& cr = res.result;
  cr.construction = "local";
  cr.method = Method::kObc;
  cr.delta = o.delta;
  cr.ebar = o.ebar;
  cr.qbar = o.qbar;
  cr.region.S = o.S;
  cr.region.s = o.s;
  cr.controller =
      "the certified input table (JSON: cells with box and input, --controller-out): u = the input of "
      "the first cell whose closed box contains the measurement; inputs chosen by minimising the "
      "predicted L(Phi_delta(xhat, u)) at each cell centre, certified by interval enclosures";
  res.table.problem = p.name();
  res.table.n = n;
  res.table.m = p.m();
  res.table.delta = o.delta.upper();
  res.table.ebar = o.ebar.upper();
  res.table.qbar = o.qbar.upper();
  auto finish = [&](LocalResult& r) {
    r.result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.result.budget.boxes = r.state_boxes;
    if (r.result.budget.stopped_by == BudgetStop::kNotRun) r.result.budget.stopped_by = BudgetStop::kConverged;
    return r;
  };
  BnbOptions bo;
  bo.max_seconds = kInf;
  bo.max_boxes = 50000;
  bo.rel_tol = 1e-4;
  bo.abs_tol = 1e-10;
  bo.parallel = o.parallel;
  Objective Lobj;
  Lobj.enclose = [&p](const IVec& b) { return p.EncloseL(b); };
  std::vector<Finding> findings;
  // (S1) and the level c.
  double c = o.c.value_or(kInf);
  if (o.check_S) {
    const BnbResult sup = Maximize(Lobj, Region::Ball(n, o.S.upper()), bo);
    res.state_boxes += sup.boxes_processed;
    const double Lhat = sup.enclosure.upper();
    if (!o.c) c = Lhat;
    findings.push_back(Less("S1 start", Lhat, c, "hypothesis-unmet:S1",
                            "sup over B_S of L = " + Num(Lhat) + " <= c = " + Num(c) + " (docs/theory.md 10.1)"));
  }
  if (!std::isfinite(c) || !(c > 0.0)) {
    cr.certificate.verdict = Verdict::kInconclusive;
    cr.certificate.reason = "nan";
    cr.certificate.findings = findings;
    return finish(res);
  }
  res.c = c;
  cr.region.c = Interval(c);
  // Domain box D = [-R, R]^n with L >= (1 + margin) c on its boundary.
  double R = std::max(o.S.upper(), o.s.upper()) * 1.25;
  double Lb = -kInf;
  for (int tries = 0; tries < 40; ++tries, R *= 1.25) {
    Lb = kInf;
    BnbOptions fo = bo;
    fo.threshold = (1.0 + o.domain_margin) * c;
    for (int i = 0; i < n && Lb > *fo.threshold; ++i)
      for (double sgn : {-1.0, 1.0}) {
        IVec face = IVec::Constant(n, Interval(-R, R));
        face[i] = Interval(sgn * R);
        const BnbResult m = Minimize(Lobj, Region::Box(face), fo);
        res.state_boxes += m.boxes_processed;
        Lb = std::min(Lb, IsFinite(m.enclosure) ? m.enclosure.lower() : -kInf);
      }
    if (Lb > (1.0 + o.domain_margin) * c) break;
  }
  res.R = R;
  if (!(Lb > c)) {
    findings.push_back(Less("domain", c, Lb, "hypothesis-unmet:domain",
                            "no box D with L > c on its boundary was found"));
    cr.certificate = Combine(findings);
    return finish(res);
  }
  const IVec D = IVec::Constant(n, Interval(-R, R));
  // ell_s = inf {L(x) : x in D, |x| >= s}.
  Region ann = Region::Annulus(n, o.s.upper(), std::sqrt(static_cast<double>(n)) * R * (1 + 1e-9));
  ann.box = D;
  BnbOptions lo = bo;  // a lower bound is all (S5) needs: a coarse tolerance, a box budget
  lo.rel_tol = 1e-3;
  lo.max_boxes = 50000;
  const BnbResult ls = Minimize(Lobj, ann, lo);
  res.state_boxes += ls.boxes_processed;
  const double ell_s = ls.enclosure.lower();
  res.ell_s = ell_s;
  if (!(ell_s > 0.0) || !std::isfinite(ell_s)) {
    findings.push_back(Less("S5 target", 0.0, ell_s, "hypothesis-unmet:S5", "no positive lower bound of ell_s"));
    cr.certificate = Combine(findings);
    return finish(res);
  }
  // Splitting a cell below ebar / 4 hardly narrows its states (X_j + B_ebar): stop there.
  const double min_width =
      o.min_cell_width > 0 ? o.min_cell_width : std::max(2.0 * R / 512.0, 0.25 * o.ebar.upper());
  LocalResult last;
  for (size_t k = 0; k < o.ell_fractions.size(); ++k) {
    Setup s;
    s.p = &p;
    s.o = &o;
    s.D = D;
    s.c = c;
    s.ell = std::min(o.ell_fractions[k] * ell_s, c);
    s.ell_s = ell_s;
    s.tail_goal = std::min(c, s.ell + 0.5 * (ell_s - s.ell));
    s.min_width = min_width;
    s.Lb = Lb;
    s.R = R;
    LocalResult base = res;
    base.result.certificate.findings = findings;
    LocalResult r = RunWithEll(s, base);
    r.result.region.ell = Interval(s.ell);
    r.result.quantities = {
        Q("c", c, c, RigorousSide::kUpper, "start level, B_S inside {L <= c}"),
        Q("ell", s.ell, s.ell, RigorousSide::kUpper, "target level"),
        Q("ell_s", ell_s, ls.enclosure.upper(), RigorousSide::kLower, "inf of L over D minus the open ball B_s"),
        Q("gamma", r.gamma, r.gamma, RigorousSide::kLower, "least certified one-step decrement on the band"),
        Q("Delta", r.Delta, r.Delta, RigorousSide::kUpper, "core overshoot at samples"),
        Q("Delta_t", r.Delta_t, r.Delta_t, RigorousSide::kUpper, "inter-sample overshoot"),
        Q("cells", static_cast<double>(r.table.cells.size()), static_cast<double>(r.table.cells.size()),
          RigorousSide::kUpper, "cells of the certified input table"),
    };
    last = std::move(r);
    if (last.result.certificate.verdict == Verdict::kCertified ||
        last.result.certificate.verdict == Verdict::kRefuted)
      break;
  }
  return finish(last);
}

namespace {
bool Certified(const LocalResult& r) { return r.result.certificate.verdict == Verdict::kCertified; }
}  // namespace

std::optional<LocalResult> LargestCertifiedDelta(const Problem& p, LocalOptions o, double lo, double hi,
                                                 int steps) {
  std::optional<LocalResult> best;
  o.delta = Interval(lo);
  LocalResult r = CertifyLocal(p, o);
  if (!Certified(r)) return best;
  best = std::move(r);
  o.delta = Interval(hi);
  r = CertifyLocal(p, o);
  if (Certified(r)) return r;
  for (int k = 0; k < steps; ++k) {
    const double mid = 0.5 * (lo + hi);
    o.delta = Interval(mid);
    r = CertifyLocal(p, o);
    if (Certified(r)) {
      lo = mid;
      best = std::move(r);
    } else {
      hi = mid;
    }
  }
  return best;
}

namespace {
template <typename Set>
std::optional<LocalResult> LargestOf(const Problem& p, LocalOptions o, double hi, int steps, Set set) {
  std::optional<LocalResult> best;
  double lo = 0.0;
  set(o, 0.0);
  LocalResult r = CertifyLocal(p, o);
  if (!Certified(r)) return best;
  best = std::move(r);
  set(o, hi);
  r = CertifyLocal(p, o);
  if (Certified(r)) return r;
  for (int k = 0; k < steps; ++k) {
    const double mid = 0.5 * (lo + hi);
    set(o, mid);
    r = CertifyLocal(p, o);
    if (Certified(r)) {
      lo = mid;
      best = std::move(r);
    } else {
      hi = mid;
    }
  }
  return best;
}
}  // namespace

std::optional<LocalResult> LargestCertifiedEbar(const Problem& p, LocalOptions o, double hi, int steps) {
  return LargestOf(p, o, hi, steps, [](LocalOptions& x, double v) { x.ebar = Interval(v); });
}

std::optional<LocalResult> LargestCertifiedQbar(const Problem& p, LocalOptions o, double hi, int steps) {
  return LargestOf(p, o, hi, steps, [](LocalOptions& x, double v) { x.qbar = Interval(v); });
}

LocalOptions LocalConstruction::FromCertifyOptions(const Problem& p, const CertifyOptions& options) {
  const ProblemDefaults d = p.defaults();
  LocalOptions o;
  o.S = options.S.value_or(Interval(d.S));
  o.s = options.s.value_or(Interval(d.s));
  o.delta = options.delta.value_or(Interval(d.delta));
  o.ebar = options.ehat.value_or(o.s / Interval(8.0));
  o.qbar = options.qhat.value_or(o.s / Interval(8.0));
  o.parallel = options.parallel;
  if (options.max_boxes) o.max_cells = *options.max_boxes;
  return o;
}

std::optional<std::string> LocalConstruction::Validate(const CertifyOptions& options) const {
  if (options.method != "obc")
    return "the local construction certifies its own input table (OBC candidates); use --method obc";
  return std::nullopt;
}

ConstructionResult LocalConstruction::Run(const Problem& p, const CertifyOptions& options,
                                          const Evidence& evidence) const {
  (void)evidence;
  LocalOptions o = FromCertifyOptions(p, options);
  std::optional<LocalResult> r;
  if (options.search_delta) {
    const double d0 = Mid(o.delta);
    r = LargestCertifiedDelta(p, o, d0 / 64.0, d0 * 8.0, 8);
  }
  if (!r) r = CertifyLocal(p, o);
  if (!options.controller_out.empty() && r->result.certificate.verdict == Verdict::kCertified) {
    std::ofstream out(options.controller_out);
    out << r->table.ToJson();
    if (!out) throw std::invalid_argument("cannot write the controller table to '" + options.controller_out + "'");
    r->result.controller += " (written to " + options.controller_out + ")";
  }
  return r->result;
}

}  // namespace fbv::bounds::local

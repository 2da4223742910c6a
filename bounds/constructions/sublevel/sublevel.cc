#include "bounds/constructions/sublevel/sublevel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>

#include "bounds/constructions/paper/paper_construction.h"  // MainJobQuantityOptions
#include "bounds/decay.h"
#include "bounds/clock.h"
#include "bounds/numeric.h"

namespace fbv::bounds {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long kDefaultBoxes = 100000;



Vec Centre(const IVec& X) {
  Vec c(X.size());
  for (int i = 0; i < X.size(); ++i) c[i] = Mid(X[i]);
  return c;
}

IVec InputBoxOf(const Problem& p) {
  const auto& U = p.input_box();
  IVec b(static_cast<int>(U.size()));
  for (size_t j = 0; j < U.size(); ++j) b[static_cast<int>(j)] = U[j];
  return b;
}

/// Componentwise hull of the gradient boxes of the pieces that can be active on X: it contains
/// every Clarke gradient of L at every point of X (Problem::EncloseGradients). Empty when a
/// gradient is not enclosed or no piece is returned.
IVec GradientHull(const Problem& p, const IVec& X) {
  const std::vector<IVec> gs = p.EncloseGradients(X);
  IVec h(X.size());
  if (gs.empty()) {
    for (int i = 0; i < X.size(); ++i) h[i] = Interval::empty();
    return h;
  }
  h = gs[0];
  for (size_t k = 1; k < gs.size(); ++k)
    for (int i = 0; i < X.size(); ++i) h[i] = Hull(h[i], gs[k][i]);
  return h;
}


/// Inputs tried on a box with centre c: the decay candidates of bounds/quantities.h and OBC's own
/// choice at c, the best grid point of U for the Euler prediction L(c + delta f(c, u)).
std::vector<Vec> EulerCandidates(const Problem& p, const Vec& c, double delta) {
  std::vector<Vec> out = DecayInputCandidates(p, c);
  const auto& U = p.input_box();
  const int m = p.m();
  const int per = m == 1 ? 41 : (m == 2 ? 15 : 3);
  long total = 1;
  for (int j = 0; j < m; ++j) total *= per;
  if (total > 4096) return out;
  Vec best;
  double best_value = kInf;
  Vec u(m);
  for (long k = 0; k < total; ++k) {
    long r = k;
    for (int j = 0; j < m; ++j) {
      const int i = static_cast<int>(r % per);
      r /= per;
      u[j] = U[j].lower() + (U[j].upper() - U[j].lower()) * i / (per - 1);
    }
    const double v = p.L(c + delta * p.F(c, u));
    if (v < best_value) {
      best_value = v;
      best = u;
    }
  }
  if (best.size() == m) out.push_back(best);
  return out;
}

/// Enclosure over the box X of the Euler (finite-step) rate
///   rate(x) = max over v in U of -(L(x + delta f(x, v)) - L(x)) / delta.
/// Lower end: for each candidate v, the centred form of h(x) = L(x + delta f(x, v)) - L(x),
/// h(X) inside h(c) + <(I + delta J_f(X, v))^T g(Y) - g(X), X - c> with Y = X + delta f(X, v)
/// and g the gradient hulls (Lebourg's mean-value theorem and Clarke's chain rule), and the
/// model's FiniteStepRateLowerBound. Upper end: every successor lies in X + delta f(X, U).
Interval EulerRate(const Problem& p, const IVec& X, const Interval& delta) {
  const int n = static_cast<int>(X.size());
  const Vec c = Centre(X);
  const IVec cb = PointBox(c);
  double lb = p.FiniteStepRateLowerBound(X, delta);
  if (std::isnan(lb)) lb = -kInf;
  const IVec gX = GradientHull(p, X);
  const Interval Lc = p.EncloseL(cb);
  for (const Vec& v : EulerCandidates(p, c, Mid(delta))) {
    const IVec V = PointBox(v);
    const IVec Y = X + delta * p.F(X, V);
    const IVec Yc = cb + delta * p.F(cb, V);
    Interval h = p.EncloseL(Yc) - Lc;
    const IVec gY = GradientHull(p, Y);
    const IMat J = p.JacobianFx(X, V);
    for (int i = 0; i < n; ++i) {
      Interval gi = -gX[i];
      for (int j = 0; j < n; ++j) gi += ((i == j ? Interval(1.0) : Interval(0.0)) + delta * J(j, i)) * gY[j];
      h += gi * (X[i] - Interval(c[i]));
    }
    if (!IsFinite(h)) continue;
    const Interval r = Interval(-h.upper()) / delta;
    if (IsFinite(r)) lb = std::max(lb, r.lower());
  }
  if (!std::isfinite(lb)) return Interval::empty();
  const IVec YU = X + delta * p.F(X, InputBoxOf(p));
  double ub = ((p.EncloseL(X) - p.EncloseL(YU)) / delta).upper();
  if (std::isnan(ub)) ub = kInf;
  return Interval(std::min(lb, ub), std::max(lb, ub), true);
}

/// Lower bound, over the box b = X x E (sampled states X, measurement errors E inside
/// [-ebar, ebar]^n), of the one-step decrement of docs/theory.md 10.4 (C5):
///   delta r(X + E) - G ((2 + delta Lf) ebar + delta qbar + Lf (M + qbar) delta^2 / 2) - eps,
/// with G, Lf, M the sups of |grad L|, |df/dx|, |f| over X inflated by rho (it contains B_rho(x)
/// for every x in X) and r the Euler rate at the measured states X + E. Upper end +inf.
Interval StepDecrement(const Problem& p, const IVec& b, const Interval& delta, const Interval& ebar,
                       const Interval& qbar, double rho, double eps) {
  const int n = p.n();
  IVec Xhat(n), Xr(n);
  for (int i = 0; i < n; ++i) {
    Xhat[i] = b[i] + b[n + i];
    Xr[i] = b[i] + Interval(-rho, rho);
  }
  const Interval r = EulerRate(p, Xhat, delta);
  if (!std::isfinite(r.lower())) return Interval::empty();
  const IVec U = InputBoxOf(p);
  const Interval G(p.EncloseGradientNorm(Xr).upper());
  const Interval Lf(SpectralNormBound(p.JacobianFx(Xr, U)).upper());
  const Interval M(Norm(p.F(Xr, U)).upper());
  const Interval err = G * ((Interval(2.0) + delta * Lf) * ebar + delta * qbar +
                            Lf * (M + qbar) * Square(delta) / Interval(2.0)) + Interval(eps);
  const Interval v = delta * Interval(r.lower()) - err;
  if (!IsFinite(v)) return Interval::empty();
  return Interval(v.lower(), kInf, true);
}

LevelConstraint LevelOfL(const Problem& p, const std::string& name, double lo, double hi) {
  LevelConstraint lc;
  lc.name = name;
  const int n = p.n();
  lc.h = [&p, n](const IVec& b) { return p.EncloseL(IVec(b.head(n))); };
  lc.lo = lo;
  lc.hi = hi;
  return lc;
}

Quantity FromBnb(const std::string& name, const BnbResult& r, RigorousSide side, const std::string& note) {
  Quantity q;
  q.name = name;
  q.enclosure = r.enclosure;
  q.side = side;
  q.witness = r.witness;
  q.boxes = r.boxes_processed;
  q.seconds = r.seconds;
  q.stop = ToString(r.stop);
  q.stopped_by = BudgetOf(r.stop);
  q.note = note;
  return q;
}

/// Finding for lhs < rhs (strict): CERTIFIED when the lower end of rhs - lhs is > 0.
Finding CheckLess(const std::string& check, const Interval& lhs, const Interval& rhs, const std::string& reason,
                  const std::string& detail) {
  Finding f = CheckLessEq(check, lhs, rhs, reason, detail);
  if (f.verdict == Verdict::kCertified && !(f.margin.lower() > 0.0)) {
    f.verdict = Verdict::kInconclusive;
    f.reason = reason;
  }
  return f;
}

Finding Failed(const std::string& check, const std::string& reason, const std::string& detail) {
  Finding f;
  f.check = check;
  f.reason = reason;
  f.detail = detail;
  return f;
}

Quantity Value(const std::string& name, const Interval& v, RigorousSide side, const std::string& note) {
  Quantity q;
  q.name = name;
  q.enclosure = v;
  q.side = side;
  q.stop = "converged";
  q.stopped_by = BudgetStop::kConverged;
  q.note = note;
  return q;
}

}  // namespace

SublevelEngine::SublevelEngine(const Problem& p, const CertifyOptions& options, double margin_fraction)
    : p_(p), o_(options), margin_fraction_(margin_fraction) {
  const QuantityOptions qo = MainJobQuantityOptions(p, options);
  setup_.S = qo.S;
  setup_.s = qo.s;
  ehat_ = qo.ehat.lower();
  qhat_ = qo.qhat.lower();
  deadline_ = std::isfinite(o_.budget_seconds) ? NowSeconds() + o_.budget_seconds : kInf;
}

BnbOptions SublevelEngine::Bnb(const std::string& label) const {
  BnbOptions bo;
  bo.rel_tol = o_.tol;
  bo.abs_tol = 0.0;
  bo.parallel = o_.parallel;
  bo.max_boxes = o_.max_boxes ? *o_.max_boxes : kDefaultBoxes;
  bo.max_seconds = std::isfinite(deadline_) ? std::max(0.02, deadline_ - NowSeconds()) : kInf;
  bo.progress = o_.progress;
  bo.progress_label = "sublevel " + label;
  return bo;
}

void SublevelEngine::Account(const BnbResult& r) {
  boxes_ += r.boxes_processed;
  stopped_by_ = Worse(stopped_by_, BudgetOf(r.stop));
}

Region SublevelEngine::KRegion(double level, bool with_inputs) const {
  const Region ball = with_inputs ? Region::Ball(p_.n(), setup_.R.enclosure.upper(), p_.input_box())
                                  : Region::Ball(p_.n(), setup_.R.enclosure.upper());
  return ball.With(LevelOfL(p_, "L <= level", -kInf, level));
}

const SublevelSetup& SublevelEngine::Setup() {
  if (setup_done_) return setup_;
  setup_done_ = true;
  SublevelSetup& st = setup_;
  const int n = p_.n();
  const double S = st.S.upper();
  Objective Lobj;
  Lobj.enclose = [this](const IVec& b) { return p_.EncloseL(b); };
  Lobj.gradient = [this](const IVec& b) { return GradientHull(p_, b); };

  // (C1) Lhat = sup over B_S of L; c = its upper end.
  BnbResult r = Maximize(Lobj, Region::Ball(n, S), Bnb("Lhat"));
  Account(r);
  st.Lhat = FromBnb("Lhat", r, RigorousSide::kUpper, "sup of L over B_S; c := its upper end");
  if (!st.Lhat.ok()) {
    st.reason = "nan:Lhat:" + st.Lhat.stop;
    return st;
  }
  st.c = st.Lhat.enclosure.upper();
  st.m = margin_fraction_ * st.c;
  st.cplus = (Interval(st.c) + Interval(st.m)).upper();

  // (C2) a shell R <= |x| <= R + h with L > c + m. Candidate radius from rays (double).
  double R = S;
  {
    std::vector<Vec> dirs;
    if (n == 1) {
      dirs = {Vec::Constant(1, 1.0), Vec::Constant(1, -1.0)};
    } else {
      std::mt19937_64 gen(20251225);
      std::normal_distribution<double> N01;
      for (int k = 0; k < 256; ++k) {
        Vec d(n);
        for (int i = 0; i < n; ++i) d[i] = N01(gen);
        dirs.push_back(d / d.norm());
      }
      for (int i = 0; i < n; ++i) {
        dirs.push_back(Vec::Unit(n, i));
        dirs.push_back(-Vec::Unit(n, i));
      }
    }
    for (const Vec& d : dirs) {
      double rr = S;
      const double step = S / 64.0;
      while (rr < 64.0 * S && p_.L(rr * d) <= st.cplus) rr += step;
      R = std::max(R, rr);
    }
    R *= 1.05;
  }
  bool proven = false;
  for (int attempt = 0; attempt < 12 && !proven; ++attempt) {
    const double h = 0.02 * R;
    BnbOptions bo = Bnb("shell");
    bo.threshold = st.cplus;
    r = Minimize(Lobj, Region::Annulus(n, R, R + h), bo);
    Account(r);
    if (std::isfinite(r.enclosure.lower()) && r.enclosure.lower() > st.cplus) {
      proven = true;
      st.shell = h;
      st.R = FromBnb("R", r, RigorousSide::kUpper,
                     "radius of the proven shell R <= |x| <= R + h with L > c + m: trajectories from B_S stay in B_R");
      st.R.enclosure = Interval(R);
      break;
    }
    R = r.witness ? std::max(1.25 * R, 1.05 * r.witness->norm()) : 1.25 * R;
  }
  if (!proven) {
    st.reason = "hypothesis-unmet:C2-shell";
    return st;
  }
  if (!(S <= st.R.enclosure.lower())) {
    st.reason = "hypothesis-unmet:C2-S-inside-R";
    return st;
  }

  // Constants on K = Omega_{c+m} cut with B_R.
  Objective G;
  G.enclose = [this](const IVec& b) { return p_.EncloseGradientNorm(b); };
  r = Maximize(G, KRegion(st.cplus, false), Bnb("LipL"));
  Account(r);
  st.LipL = FromBnb("LipL_K", r, RigorousSide::kUpper, "sup of the Clarke gradient norm of L over K = {L <= c + m} in B_R");
  Objective Lf;
  Lf.enclose = [this, n](const IVec& b) {
    return SpectralNormBound(p_.JacobianFx(IVec(b.head(n)), IVec(b.tail(p_.m()))));
  };
  r = Maximize(Lf, KRegion(st.cplus, true), Bnb("Lipf"));
  Account(r);
  st.Lipf = FromBnb("Lipf_K", r, RigorousSide::kUpper, "sup over K x U of the spectral norm of df/dx");
  Objective M;
  M.enclose = [this, n](const IVec& b) { return Norm(p_.F(IVec(b.head(n)), IVec(b.tail(p_.m())))); };
  r = Maximize(M, KRegion(st.cplus, true), Bnb("Mtilde"));
  Account(r);
  st.Mtilde = FromBnb("Mtilde_K", r, RigorousSide::kUpper, "sup over K x U of |f(x, u)|");
  r = Minimize(Lobj, Region::Annulus(n, st.s.lower(), st.R.enclosure.upper()), Bnb("ell_s"));
  Account(r);
  st.ells = FromBnb("ell_s", r, RigorousSide::kLower, "inf of L over s <= |x| <= R: L < ell_s in B_R implies |x| < s");
  for (const Quantity* q : {&st.LipL, &st.Lipf, &st.Mtilde, &st.ells}) {
    if (!q->ok()) {
      st.reason = "nan:" + q->name + ":" + q->stop;
      return st;
    }
  }
  st.boxes = boxes_;
  st.stopped_by = stopped_by_;
  st.ok = true;
  return st;
}

Interval SublevelEngine::Reach(double a, const Interval& delta, const Interval& qbar, double rho) {
  const int n = p_.n();
  const IVec U = InputBoxOf(p_);
  // For x in a box X of Omega_a, one period moves the state by at most r_X := delta (M_X + qbar),
  // M_X the sup of |f| over (X + [-rho, rho]^n) x U (it contains B_rho(x), inside K by (C3)).
  // The function maximised is psi(x) = sup of L over B_{r_X}(x); over X it is at most
  // min(L(X + [-r_X, r_X]^n), L(X) + G(X + [-r_X, r_X]^n) r_X) and at least L(X); at a point,
  // at least the largest L at the centre and the corners of the box of half-width r_x / sqrt(n).
  const auto inflate = [n](const IVec& b, double r) {
    IVec out(n);
    for (int i = 0; i < n; ++i) out[i] = b[i] + Interval(-r, r);
    return out;
  };
  const auto radius = [this, &U, inflate, delta, qbar, rho](const IVec& b) {
    const Interval M(Norm(p_.F(inflate(b, rho), U)).upper());
    const Interval r = delta * (M + qbar);
    return std::isfinite(r.upper()) ? std::min(r.upper(), rho) : rho;
  };
  const auto upper = [this, inflate](const IVec& b, double r) {
    if (!std::isfinite(r)) return kInf;
    const IVec Xr = inflate(b, r);
    double hi = p_.EncloseL(Xr).upper();
    const Interval lip = p_.EncloseL(b) + Interval(p_.EncloseGradientNorm(Xr).upper()) * Interval(r);
    if (!std::isnan(lip.upper())) hi = std::isnan(hi) ? lip.upper() : std::min(hi, lip.upper());
    return hi;
  };
  Objective f;
  f.enclose = [this, radius, upper](const IVec& b) {
    const Interval lo = p_.EncloseL(b);
    const double hi = upper(b, radius(b));
    if (IsEmpty(lo) || std::isnan(hi) || !std::isfinite(hi)) return Interval::empty();
    return Interval(std::min(lo.lower(), hi), hi, true);
  };
  f.at_point = [this, radius, upper, n](const Vec& x) {
    const IVec xb = PointBox(x);
    const double r = radius(xb);
    const double hi = upper(xb, r);
    double best = p_.EncloseL(xb).lower();
    const int corners = n <= 6 && std::isfinite(r) ? (1 << n) : 0;
    const double h = r / std::sqrt(static_cast<double>(n)) * (1.0 - 1e-12);
    for (int k = 0; k < corners; ++k) {
      Vec z = x;
      for (int i = 0; i < n; ++i) z[i] += (k >> i) & 1 ? h : -h;
      best = std::max(best, p_.EncloseL(PointBox(z)).lower());
    }
    if (std::isnan(hi) || !std::isfinite(hi) || std::isnan(best)) return Interval::empty();
    return Interval(std::min(best, hi), hi, true);
  };
  BnbOptions bo = Bnb("reach");
  bo.rel_tol = std::max(o_.tol, 1e-2);
  bo.max_boxes = std::min<long>(bo.max_boxes, 1500L * p_.n());
  const BnbResult r = Maximize(f, KRegion(a, false), bo);
  Account(r);
  if (r.stop == BnbStop::kEmptyRegion) return Interval(a);
  if (!std::isfinite(r.enclosure.upper())) return Interval::empty();
  return Interval(std::max(a, r.enclosure.upper()));
}

SublevelTrial SublevelEngine::Trial(const Interval& delta, const Interval& ebar, const Interval& qbar) {
  const SublevelSetup& st = Setup();
  if (!st.ok) throw std::logic_error("SublevelEngine::Trial: setup failed: " + st.reason);
  SublevelTrial t;
  t.delta = delta;
  t.ebar = ebar;
  t.qbar = qbar;
  const long boxes0 = boxes_;
  const Interval G(st.LipL.enclosure.upper()), Lf(st.Lipf.enclosure.upper()), M(st.Mtilde.enclosure.upper());
  const Interval c(st.c), cplus(st.cplus), ells(st.ells.enclosure.lower());
  const Interval Mq = M + qbar;
  const Interval rho_f = delta * Mq;
  t.rho = ebar + rho_f;
  auto& F = t.findings;
  F.push_back(CheckLessEq("C1 start", Interval(st.Lhat.enclosure.upper()), c, "hypothesis-unmet:C1",
                          "Lhat = sup_{B_S} L <= c (docs/theory.md 10.4)"));
  // The shell itself is proven in Setup (a run without it ends there, hypothesis-unmet:C2-shell);
  // S <= R is checked here in interval arithmetic, so the finding carries its own margin.
  F.push_back(CheckLessEq("C2 shell", st.S, Interval(st.R.enclosure.lower()), "hypothesis-unmet:C2-shell",
                          "L > c + m on R <= |x| <= R + h (proven) and S <= R"));
  F.push_back(CheckLess("C3 margin", c + G * t.rho, cplus, "hypothesis-unmet:C3-margin",
                        "c + LipL (ebar + delta (Mtilde + qbar)) < c + m: every point a step touches lies in K"));
  const double t_start = NowSeconds();
  const auto finish = [&] {
    const Certificate cert = Combine(F);
    t.certified = cert.verdict == Verdict::kCertified;
    t.reason = cert.reason;
    t.boxes = boxes_ - boxes0;
    t.stopped_by = stopped_by_;
    if (std::getenv("FBV_SUBLEVEL_TRACE"))
      std::fprintf(stderr, "sublevel trial delta %.6g ebar %.6g qbar %.6g: %s ell %.4g gamma %.3g, %ld boxes, %.3f s\n",
                   delta.lower(), ebar.lower(), qbar.lower(), t.certified ? "CERTIFIED" : t.reason.c_str(), t.ell,
                   IsFinite(t.gamma) ? t.gamma.lower() : std::nan(""), t.boxes, NowSeconds() - t_start);
    return t;
  };
  if (F.back().verdict != Verdict::kCertified) return finish();

  // Candidate pass (double sampling, never evidence): a sampled state of the band level <= L <= c
  // whose decrement bound is <= 0 ends the trial (INCONCLUSIVE). The bound at a state does not
  // depend on ell, so a failure above the largest possible ell fails every ell.
  const double eps = kSublevelOptTolerance;
  const double rho = t.rho.upper();
  const auto sampled_failure = [&](double level) {
    std::mt19937_64 gen(20251226);
    std::uniform_real_distribution<double> U01(-1.0, 1.0);
    const double Rr = st.R.enclosure.upper();
    int tried = 0;
    for (int k = 0; k < 4000 && tried < 300; ++k) {
      Vec x(p_.n());
      for (int i = 0; i < p_.n(); ++i) x[i] = Rr * U01(gen);
      if (x.norm() > Rr) continue;
      const double Lx = p_.L(x);
      if (Lx < level || Lx > st.c) continue;
      ++tried;
      Vec xe(2 * p_.n());
      for (int i = 0; i < p_.n(); ++i) {
        xe[i] = x[i];
        xe[p_.n() + i] = ebar.upper() * U01(gen);
      }
      const Interval v = StepDecrement(p_, PointBox(xe), delta, ebar, qbar, rho, eps);
      if (!(v.lower() > 0.0)) {
        F.push_back(Failed("C5 decrease", "hypothesis-unmet:C5-decrease:sampled",
                           "the decrement bound gamma(x) is <= 0 at a sampled state of the band (a failed "
                           "sufficient condition, not a refutation)"));
        return true;
      }
    }
    return false;
  };
  if (sampled_failure(0.98 * std::min(ells.lower(), st.c))) return finish();

  // ell: the largest level with Reach(Reach(ell)) < ell_s: first 0.98 top, else a bisection in
  // log scale between top 1e-8 and top (Reach is nondecreasing in the level).
  const double top = std::min(ells.lower(), st.c);
  Interval best1 = Interval::empty(), best2 = Interval::empty();
  const auto passes = [&](double level) {
    const Interval l1 = Reach(level, delta, qbar, t.rho.upper());
    const Interval l2 = IsFinite(l1) ? Reach(l1.upper(), delta, qbar, t.rho.upper()) : Interval::empty();
    if (!CertainlyLess(l2, ells)) return false;
    best1 = l1;
    best2 = l2;
    return true;
  };
  double lo = 0.0;
  if (top > 0.0 && passes(0.98 * top)) {
    lo = 0.98 * top;
  } else if (top > 0.0 && passes(1e-8 * top)) {
    double a = std::log(1e-8 * top), b = std::log(0.98 * top);
    lo = 1e-8 * top;
    for (int k = 0; k < 6; ++k) {
      const double mid = 0.5 * (a + b);
      if (passes(std::exp(mid))) {
        a = mid;
        lo = std::exp(mid);
      } else {
        b = mid;
      }
    }
  }
  t.ell = lo;
  t.ell1 = best1;
  t.ell2 = best2;
  if (!(t.ell > 0.0)) {
    F.push_back(Failed("C7 target", "hypothesis-unmet:C7-target",
                       "no level ell > 0 with Reach(Reach(ell)) < ell_s: one period's motion delta (Mtilde + qbar) "
                       "is too large for the target"));
    return finish();
  }
  F.push_back(CheckLessEq("C6 core overshoot", t.ell1, c, "hypothesis-unmet:C6",
                          "ell1 := Reach_{delta(Mtilde+qbar)}(ell) <= c"));
  F.push_back(CheckLess("C7 target", t.ell2, ells, "hypothesis-unmet:C7-target",
                        "ell2 := Reach_{delta(Mtilde+qbar)}(ell1) < ell_s"));

  // (C5) decrease on the band of sampled states ell <= L <= c, with constants local to B_rho(x).
  t.ell_minus = (Interval(t.ell) - G * ebar).lower();
  t.band_hi = (c + G * ebar).upper();
  Objective dec;
  dec.enclose = [this, delta, ebar, qbar, rho, eps](const IVec& b) {
    return StepDecrement(p_, b, delta, ebar, qbar, rho, eps);
  };
  const std::vector<Interval> ebox(p_.n(), Interval(-ebar.upper(), ebar.upper()));
  const Region band =
      Region::Ball(p_.n(), st.R.enclosure.upper(), ebox).With(LevelOfL(p_, "band", t.ell, st.c));
  if (sampled_failure(t.ell)) return finish();
  // Point values: the bound at the point (both ends). Boxes are dropped only when their lower
  // bound exceeds such a value, so min(lo, hi) bounds the lower ends of every box of the cover.
  dec.at_point = [this, delta, ebar, qbar, rho, eps](const Vec& x) {
    const Interval v = StepDecrement(p_, PointBox(x), delta, ebar, qbar, rho, eps);
    return IsEmpty(v) ? v : Interval(v.lower());
  };
  BnbOptions bo = Bnb("decrement");
  bo.threshold = 0.0;
  BnbResult r = Minimize(dec, band, bo);
  Account(r);
  if (!IsEmpty(r.enclosure))
    r.enclosure = Interval(std::min(r.enclosure.lower(), r.enclosure.upper()), r.enclosure.upper(), true);
  t.rate = FromBnb("gamma", r, RigorousSide::kLower,
                   "inf over the band ell <= L <= c of the step decrement bound gamma(x) = delta r(B_ebar(x)) - "
                   "LipL_x ((2 + delta Lipf_x) ebar + delta qbar + Lipf_x (Mtilde_x + qbar) delta^2/2) - eps_opt, "
                   "constants on B_rho(x), r the Euler rate (docs/theory.md 10.4 (C5))");
  if (std::isfinite(r.enclosure.lower())) {
    t.rate.enclosure = Interval(r.enclosure.lower(), std::max(r.enclosure.lower(), 0.0), true);
    t.gamma = Interval(r.enclosure.lower());
  }
  F.push_back(CheckLess("C5 decrease", Interval(0.0), t.gamma, "hypothesis-unmet:C5-decrease:" + t.rate.stop,
                        "gamma := inf over the band of gamma(x) > 0"));
  return finish();
}

std::optional<SublevelTrial> SublevelEngine::LargestDelta(const Interval& ebar, const Interval& qbar, double cap) {
  const SublevelSetup& st = Setup();
  if (!st.ok) return std::nullopt;
  // Closed-form cap from (C3): delta < (m / LipL - ebar) / (Mtilde + qbar).
  const Interval G(st.LipL.enclosure.upper()), M(st.Mtilde.enclosure.upper());
  const Interval d3 = (Interval(st.m) / G - ebar) / (M + qbar);
  double top = std::min(cap, d3.lower() * (1.0 - 1e-9));
  if (!(top > 0.0) || !std::isfinite(top)) return std::nullopt;
  std::optional<SublevelTrial> best;
  double fail_above = top;
  double d = top;
  const int grid = ebar.upper() > 0.0 || qbar.upper() > 0.0 ? 14 : 24;
  for (int j = 0; j < grid; ++j) {
    SublevelTrial t = Trial(Interval(d), ebar, qbar);
    if (t.certified) {
      best = std::move(t);
      break;
    }
    fail_above = d;
    d *= 0.70710678118654752;
  }
  if (!best) return std::nullopt;
  if (fail_above > best->delta.lower()) {
    double lo = best->delta.lower(), hi = fail_above;
    for (int k = 0; k < 5; ++k) {
      const double mid = 0.5 * (lo + hi);
      SublevelTrial t = Trial(Interval(mid), ebar, qbar);
      if (t.certified) {
        lo = mid;
        best = std::move(t);
      } else {
        hi = mid;
      }
    }
  }
  return best;
}

std::optional<SublevelTrial> SublevelEngine::LargestNoise(const Interval& delta, const Interval& ebar,
                                                           const Interval& qbar, int steps) {
  const SublevelSetup& st = Setup();
  if (!st.ok) return std::nullopt;
  SublevelTrial full = Trial(delta, ebar, qbar);
  if (full.certified) return full;
  SublevelTrial zero = Trial(delta, Interval(0.0), Interval(0.0));
  if (!zero.certified) return std::nullopt;
  std::optional<SublevelTrial> best = std::move(zero);
  // Descend t by factors of 4 (down to 4^-6) to the first certified fraction, then bisect between
  // it and the failed fraction above.
  double lo = 0.0, hi = 1.0;
  for (double t = 0.25; t >= 1.0 / 4096.0; t *= 0.25) {
    SublevelTrial tr = Trial(delta, Interval(ebar.lower() * t), Interval(qbar.lower() * t));
    if (tr.certified) {
      lo = t;
      best = std::move(tr);
      break;
    }
    hi = t;
  }
  if (lo == 0.0) return best;
  for (int k = 0; k < steps; ++k) {
    const double mid = 0.5 * (lo + hi);
    SublevelTrial t = Trial(delta, Interval(ebar.lower() * mid), Interval(qbar.lower() * mid));
    if (t.certified) {
      lo = mid;
      best = std::move(t);
    } else {
      hi = mid;
    }
  }
  return best;
}

std::optional<Counterexample> SublevelEngine::FindDecayViolation(double lo, double hi) {
  const SublevelSetup& st = Setup();
  if (!st.ok || !(lo <= hi)) return std::nullopt;
  const Region band = Region::Ball(p_.n(), st.R.enclosure.upper()).With(LevelOfL(p_, "decay band", lo, hi));
  Objective w;
  w.enclose = [this](const IVec& b) { return EncloseDecayRate(p_, b); };
  BnbOptions bo = Bnb("decay on the band");
  bo.threshold = 0.0;
  bo.stop_at_point = 0.0;
  bo.max_boxes = std::min<long>(bo.max_boxes, 50000);
  const BnbResult r = Minimize(w, band, bo);
  Account(r);
  if (!r.witness) return std::nullopt;
  const Vec& x = *r.witness;
  const Interval dini = p_.EncloseDini(PointBox(x), InputBoxOf(p_));
  if (IsEmpty(dini) || !(dini.lower() >= 0.0) || !band.CertainlyContains(x)) return std::nullopt;
  Counterexample ce;
  ce.violation.x = x;
  ce.violation.min_dini = dini;
  ce.violation.L = p_.EncloseL(PointBox(x));
  ce.violation.norm = x.norm();
  char buf[160];
  std::snprintf(buf, sizeof buf, "L(x) in [%.9g, %.9g], inside the decay band %.9g <= L <= %.9g", ce.violation.L.lower(),
                ce.violation.L.upper(), lo, hi);
  ce.violation.why_in_annulus = buf;
  ce.in_band = true;
  ce.refutes = "the CLF's decay on the sublevel band: every u in U gives D_{f(x,u)} L(x) >= 0 there";
  return ce;
}

ConstructionResult SublevelConstruction::Run(const Problem& p, const CertifyOptions& options,
                                             const Evidence& evidence) const {
  (void)evidence;
  return RunWithTradeoff(p, options, nullptr);
}

ConstructionResult SublevelConstruction::RunWithTradeoff(const Problem& p, const CertifyOptions& o,
                                                         std::vector<TradeoffPoint>* tradeoff) const {
  if (auto msg = o.Validate()) throw std::invalid_argument(*msg);
  const double t0 = NowSeconds();
  ConstructionResult res;
  res.construction = "sublevel";
  res.method = ParseMethod(o.method).value_or(Method::kObc);
  res.controller = "OBC: u_k in argmin_{u in U} L(xhat_k + delta f(xhat_k, u)) with xhat_k = x_k + e_k, held on "
                   "[k delta, (k+1) delta); any input within 1e-9 (in L) of that minimum is covered";
  auto first = std::make_unique<SublevelEngine>(p, o, 0.5);
  res.region.S = first->Setup().S;
  res.region.s = first->Setup().s;
  long boxes_other = 0;
  BudgetStop stop_other = BudgetStop::kNotRun;
  std::unique_ptr<SublevelEngine> chosen;
  const auto done = [&] {
    const SublevelEngine& e = chosen ? *chosen : *first;
    res.budget.boxes = e.boxes() + boxes_other;
    res.budget.stopped_by = Worse(e.stopped_by(), stop_other);
    res.budget.reproducible = res.budget.stopped_by != BudgetStop::kSeconds;
    res.seconds = NowSeconds() - t0;
    return res;
  };
  if (res.method != Method::kObc) {
    Finding f = Failed("sublevel construction for " + ToString(res.method),
                       res.method == Method::kDia ? "dia-seed-infeasible" : "not-implemented:infc-sublevel",
                       res.method == Method::kDia
                           ? "DiA has no nominal (r, delta) certificate (docs/theory.md P1); the band changes the "
                             "constants, not the infeasibility"
                           : "the band version of the InfC certificate I1-I5 (docs/theory.md 10.4) is not implemented");
    res.certificate = Combine({f});
    return done();
  }
  // The margin m = fraction c: 1/2 first; 2 as well when searching delta (a larger K allows a
  // larger delta in (C3), at the price of larger constants), or when 1/2 certifies nothing.
  std::optional<SublevelTrial> best;
  std::optional<SublevelTrial> last;
  const bool search = !o.delta || o.search_delta;
  for (double fraction : {0.5, 2.0}) {
    std::unique_ptr<SublevelEngine> eng = fraction == 0.5 ? std::move(first) : std::make_unique<SublevelEngine>(p, o, fraction);
    if (fraction != 0.5 && !search && best) break;
    const SublevelSetup& st = eng->Setup();
    std::optional<SublevelTrial> b, l;
    if (st.ok) {
      const Interval ehat(eng->ehat()), qhat(eng->qhat());
      if (!search) {
        b = eng->LargestNoise(*o.delta, ehat, qhat);
        if (!b) l = eng->Trial(*o.delta, ehat, qhat);
      } else {
        const double cap = o.search_delta ? kInf : p.defaults().delta;
        for (double frac : {1.0, 0.25, 0.0625, 0.0}) {
          b = eng->LargestDelta(Interval(ehat.lower() * frac), Interval(qhat.lower() * frac), cap);
          if (b) break;
        }
        if (!b) {
          const double d = o.delta ? o.delta->lower() : p.defaults().delta;
          l = eng->Trial(Interval(d), Interval(0.0), Interval(0.0));
        }
      }
    }
    const auto better = [](const SublevelTrial& x, const SublevelTrial& y) {
      return x.delta.lower() > y.delta.lower() ||
             (x.delta.lower() == y.delta.lower() && x.ebar.lower() > y.ebar.lower());
    };
    const bool take = !chosen || (b && (!best || better(*b, *best)));
    if (take) {
      if (chosen) {
        boxes_other += chosen->boxes();
        stop_other = Worse(stop_other, chosen->stopped_by());
      }
      chosen = std::move(eng);
      best = b;
      last = l;
    } else {
      boxes_other += eng->boxes();
      stop_other = Worse(stop_other, eng->stopped_by());
    }
  }
  SublevelEngine& eng = *chosen;
  const SublevelSetup& st = eng.Setup();
  for (const Quantity* q : {&st.Lhat, &st.R, &st.LipL, &st.Lipf, &st.Mtilde, &st.ells})
    if (q->stop != "not run") res.quantities.push_back(*q);
  if (!st.ok) {
    res.certificate = Combine({Failed("sublevel setup", st.reason, "Lhat, the shell, the constants on K, ell_s")});
    return done();
  }
  res.region.c = Interval(st.c);
  res.quantities.push_back(Value("c", Interval(st.c), RigorousSide::kBoth, "start level: B_S inside {L <= c}"));
  res.quantities.push_back(Value("m", Interval(st.m), RigorousSide::kBoth, "level margin: K = {L <= c + m} in B_R"));
  const Interval ehat(eng.ehat()), qhat(eng.qhat());
  if (best && tradeoff) {
    tradeoff->push_back({best->delta, best->ebar, best->qbar});
    for (double f : {0.5, 0.25, 0.125}) {
      const Interval d(best->delta.lower() * f);
      if (auto t = eng.LargestNoise(d, ehat, qhat, 6)) tradeoff->push_back({t->delta, t->ebar, t->qbar});
    }
    int i = 0;
    for (const TradeoffPoint& tp : *tradeoff) {
      char note[200];
      std::snprintf(note, sizeof note, "certified trade-off point %d: delta = %.6g, ebar = %.6g, qbar = %.6g", i,
                    tp.delta.lower(), tp.ebar.lower(), tp.qbar.lower());
      res.quantities.push_back(Value("tradeoff[" + std::to_string(i) + "].delta", tp.delta, RigorousSide::kLower, note));
      res.quantities.push_back(Value("tradeoff[" + std::to_string(i) + "].ebar", tp.ebar, RigorousSide::kLower, note));
      res.quantities.push_back(Value("tradeoff[" + std::to_string(i) + "].qbar", tp.qbar, RigorousSide::kLower, note));
      ++i;
    }
  }
  const SublevelTrial& fin = best ? *best : *last;
  res.region.ell = Interval(fin.ell);
  res.delta = fin.delta;
  res.ebar = fin.ebar;
  res.qbar = fin.qbar;
  res.quantities.push_back(Value("ell", Interval(fin.ell), RigorousSide::kBoth, "target level"));
  res.quantities.push_back(Value("ell_minus", Interval(fin.ell_minus), RigorousSide::kBoth,
                                 "lower edge of the decay band, ell - LipL ebar"));
  res.quantities.push_back(Value("band_hi", Interval(fin.band_hi), RigorousSide::kBoth,
                                 "upper edge of the decay band, c + LipL ebar"));
  if (IsFinite(fin.ell1)) res.quantities.push_back(Value("ell1", fin.ell1, RigorousSide::kUpper, "Reach(ell)"));
  if (IsFinite(fin.ell2)) res.quantities.push_back(Value("ell2", fin.ell2, RigorousSide::kUpper, "Reach(ell1)"));
  if (fin.rate.stop != "not run") res.quantities.push_back(fin.rate);
  std::vector<Finding> findings = fin.findings;
  if (!best) {
    // Every target level satisfies ell < ell_s ((C7)), so the band ell_s <= L <= c is part of the
    // band of every sublevel construction with this S and s: a violation there refutes them all.
    const double lo = fin.ell > 0.0 ? std::min(fin.ell, st.ells.enclosure.lower()) : st.ells.enclosure.lower();
    if (auto ce = eng.FindDecayViolation(lo, st.c)) {
      Finding f;
      f.check = "decay on the band of the sampled states, L <= c";
      f.verdict = Verdict::kRefuted;
      f.witness = ce->violation.x;
      f.margin = -ce->violation.min_dini;
      f.reason = "no-decay-direction-in-band";
      f.detail = ce->violation.why_in_annulus + ": " + ce->refutes;
      findings.insert(findings.begin(), f);
      res.counterexample = *ce;
    }
  }
  res.certificate = Combine(std::move(findings));
  return done();
}

const Construction& SublevelConstructionInstance() {
  static const SublevelConstruction instance;
  return instance;
}

}  // namespace fbv::bounds

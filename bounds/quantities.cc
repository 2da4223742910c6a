#include "bounds/quantities.h"

#include "bounds/decay.h"
#include "bounds/quantity_table.h"
#include "bounds/clock.h"
#include "bounds/numeric.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string_view>
#include <tuple>

namespace fbv::bounds {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();



IVec InputBox(const Problem& p) {
  IVec u(p.m());
  for (int j = 0; j < p.m(); ++j) u[j] = p.input_box()[j];
  return u;
}

/// Outward enclosure of the Euclidean norm of a point.
Interval NormOf(const Vec& x) {
  Interval q(0.0);
  for (int i = 0; i < x.size(); ++i) q += Square(Interval(x[i]));
  return sqrt(q);
}

Interval HullOf(double lo, double hi) {
  if (std::isnan(lo) || std::isnan(hi) || lo > hi) return Interval::empty();
  return Interval(lo, hi, true);
}

/// Hull of the gradient boxes of the pieces that can be active (encloses the Clarke gradient). A
/// piece whose enclosure is empty in a component (not enclosed, e.g. a sqrt reaching 0) makes
/// that component empty (bounds::Hull), so that the centred form is not used on the box.
IVec GradientHull(const Problem& p, const IVec& box) {
  const std::vector<IVec> gs = p.EncloseGradients(box);
  if (gs.empty()) return IVec();
  IVec h = gs[0];
  for (size_t k = 1; k < gs.size(); ++k) {
    if (gs[k].size() != h.size()) return IVec();
    for (int i = 0; i < h.size(); ++i) h[i] = Hull(h[i], gs[k][i]);
  }
  return h;
}

/// Double estimate of the farthest point of {L <= tau} near x0 (with L(x0) <= tau): along a ray
/// of direction d, the crossing r(d) in [0, rmax] found by bisection (L(r d) <= tau below it),
/// maximised over d by a shrinking random local search; returns r(d) d for the best d. A
/// candidate for the Sstar test, which then certifies or refutes it; never a bound by itself.
Vec SublevelFarPoint(const Problem& p, const Vec& x0, double tau, double rmax) {
  const double r0 = x0.norm();
  if (!(r0 > 0.0) || !(p.L(x0) <= tau) || !(rmax > r0)) return x0;
  const auto crossing = [&](const Vec& d) {
    double lo = 0.0, hi = rmax;
    if (p.L(rmax * d) <= tau) return rmax;
    for (int it = 0; it < 60 && hi - lo > 1e-15 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (p.L(mid * d) <= tau) lo = mid;
      else hi = mid;
    }
    return lo;
  };
  std::mt19937_64 gen(kSstarEstimateSeed);
  std::normal_distribution<double> n01;
  Vec d = x0 / r0;
  double best = crossing(d);
  double step = 0.1;
  int fails = 0;
  for (int it = 0; it < 2000 && step > 1e-10; ++it) {
    Vec e = d;
    for (int i = 0; i < e.size(); ++i) e[i] += step * n01(gen);
    const double ne = e.norm();
    if (!(ne > 0.0)) continue;
    e /= ne;
    const double r = crossing(e);
    if (r > best) {
      best = r;
      d = e;
      fails = 0;
    } else if (++fails >= 2 * static_cast<int>(d.size())) {
      step *= 0.5;
      fails = 0;
    }
  }
  return best * d;
}

Objective LObjective(const Problem& p) {
  Objective f;
  f.enclose = [&p](const IVec& b) { return p.EncloseL(b); };
  f.gradient = [&p](const IVec& b) { return GradientHull(p, b); };
  return f;
}

}  // namespace

std::vector<Vec> DecayInputCandidates(const Problem& p, const Vec& c) {
  const int m = p.m();
  const auto& U = p.input_box();
  std::vector<Vec> out;
  const ClfPoint cp = p.EvalL(c);
  const auto add = [&out](const Vec& u) {
    for (const Vec& v : out)
      if ((v - u).norm() == 0.0) return;
    out.push_back(u);
  };
  if (p.control_affine() && !cp.active_gradients.empty()) {
    const Mat G = p.InputMatrix(c);
    for (const Vec& g : cp.active_gradients) {
      const Vec h = G.transpose() * g;
      Vec u(m);
      for (int j = 0; j < m; ++j)
        u[j] = h[j] > 0 ? U[j].lower() : (h[j] < 0 ? U[j].upper() : Mid(U[j]));
      add(u);
    }
    return out;
  }
  // General f: the best of the vertices (m <= 4) and the centre of U, by the double Dini value.
  std::vector<Vec> cands;
  Vec centre(m);
  for (int j = 0; j < m; ++j) centre[j] = Mid(U[j]);
  cands.push_back(centre);
  if (m <= 4) {
    for (int mask = 0; mask < (1 << m); ++mask) {
      Vec u(m);
      for (int j = 0; j < m; ++j) u[j] = (mask >> j & 1) ? U[j].upper() : U[j].lower();
      cands.push_back(u);
    }
  }
  double best = kInf;
  Vec best_u = centre;
  for (const Vec& u : cands) {
    const Vec f = p.F(c, u);
    double d = kInf;
    for (const Vec& g : cp.active_gradients) d = std::min(d, g.dot(f));
    if (d < best) {
      best = d;
      best_u = u;
    }
  }
  out.push_back(best_u);
  return out;
}

namespace {

void Absorb(Quantity& q, const BnbResult& r) {
  q.boxes += r.boxes_processed;
  q.seconds += r.seconds;
  q.stop = ToString(r.stop);
  q.stopped_by = Worse(q.stopped_by, BudgetOf(r.stop));
}

/// NowSeconds() < end; otherwise records that the clock ended `q`'s phase loop and returns false.
bool BeforeDeadline(double end, Quantity& q) {
  if (NowSeconds() < end) return true;
  q.stopped_by = Worse(q.stopped_by, BudgetStop::kSeconds);
  return false;
}

BnbOptions SearchOptions(const QuantityOptions& o, double seconds, const char* label) {
  BnbOptions b;
  b.progress = o.progress;
  b.progress_label = label;
  b.rel_tol = o.tol;
  b.abs_tol = 0.0;
  b.max_boxes = o.max_boxes;
  b.max_seconds = std::max(seconds, 1e-3);
  b.parallel = o.parallel;
  return b;
}

}  // namespace

std::string ToString(RigorousSide side) {
  switch (side) {
    case RigorousSide::kUpper: return "upper";
    case RigorousSide::kLower: return "lower";
    case RigorousSide::kBoth: return "both";
  }
  return "unknown";
}

double Quantity::rigorous() const {
  if (!ok()) return std::numeric_limits<double>::quiet_NaN();
  return side == RigorousSide::kLower ? enclosure.lower() : enclosure.upper();
}

std::vector<const Quantity*> Quantities::All() const {
  return {&Lhat, &Sstar, &Sreach, &Lhatstar, &LipL, &Lipf, &Mtilde, &shat, &lhat, &sstar, &wbar};
}

std::vector<Quantity*> Quantities::All() {
  return {&Lhat, &Sstar, &Sreach, &Lhatstar, &LipL, &Lipf, &Mtilde, &shat, &lhat, &sstar, &wbar};
}

bool Quantities::reproducible() const {
  if (!clock_stopped.empty()) return false;
  for (const Quantity* q : All())
    if (q->stopped_by == BudgetStop::kSeconds) return false;
  return true;
}

Interval SpectralNormBound(const IMat& J) {
  const int r = static_cast<int>(J.rows()), c = static_cast<int>(J.cols());
  if (r == 0 || c == 0) return Interval(0.0);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j)
      if (!IsFinite(J(i, j))) return Interval::empty();
  IMat M(r, c);
  Mat mid(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) {
      M(i, j) = Interval(boost::numeric::norm(J(i, j)));
      mid(i, j) = Mid(J(i, j));
    }
  // Upper 1: Frobenius.
  Interval fro(0.0);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) fro += Square(J(i, j));
  double upper = sqrt(fro).upper();
  // Upper 2: Gershgorin on J^T J (every symmetric matrix in the interval product).
  double gersh = 0.0;
  for (int i = 0; i < c; ++i) {
    Interval row(0.0);
    for (int k = 0; k < r; ++k) row += Square(J(k, i));
    for (int j = 0; j < c; ++j) {
      if (j == i) continue;
      Interval bij(0.0);
      for (int k = 0; k < r; ++k) bij += J(k, i) * J(k, j);
      row += Interval(boost::numeric::norm(bij));
    }
    gersh = std::max(gersh, row.upper());
  }
  upper = std::min(upper, sqrt(Interval(gersh)).upper());
  // Upper 3: ||J|| <= || |J| || = sqrt(rho(M^T M)) <= sqrt(max_i (M^T M v)_i / v_i) for v > 0.
  Mat Md(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) Md(i, j) = M(i, j).upper();
  Vec v = Vec::Ones(c);
  const Mat A = Md.transpose() * Md;
  for (int it = 0; it < 60; ++it) {
    Vec w = A * v;
    const double nw = w.norm();
    if (!(nw > 0.0) || !std::isfinite(nw)) break;
    v = w / nw;
  }
  for (int j = 0; j < c; ++j) v[j] = std::max(v[j], 1e-9);
  {
    IVec t = IVec::Zero(r);
    for (int i = 0; i < r; ++i) {
      Interval s(0.0);
      for (int j = 0; j < c; ++j) s += M(i, j) * Interval(v[j]);
      t[i] = s;
    }
    double ratio = 0.0;
    for (int j = 0; j < c; ++j) {
      Interval s(0.0);
      for (int i = 0; i < r; ++i) s += M(i, j) * t[i];
      ratio = std::max(ratio, (s / Interval(v[j])).upper());
    }
    upper = std::min(upper, sqrt(Interval(ratio)).upper());
  }
  // Lower: |J v| / |v| for a power-iteration vector of mid^T mid, and the column norms.
  Vec y = Vec::Ones(c);
  const Mat B = mid.transpose() * mid;
  for (int it = 0; it < 60; ++it) {
    Vec w = B * y;
    const double nw = w.norm();
    if (!(nw > 0.0) || !std::isfinite(nw)) break;
    y = w / nw;
  }
  double lower = 0.0;
  const auto try_vector = [&](const Vec& x) {
    Interval nx(0.0), njx(0.0);
    for (int j = 0; j < c; ++j) nx += Square(Interval(x[j]));
    for (int i = 0; i < r; ++i) {
      Interval s(0.0);
      for (int j = 0; j < c; ++j) s += J(i, j) * Interval(x[j]);
      njx += Square(s);
    }
    if (nx.lower() > 0.0) lower = std::max(lower, sqrt(njx / nx).lower());
  };
  if (y.norm() > 0.0) try_vector(y);
  for (int j = 0; j < c; ++j) try_vector(Vec::Unit(c, j));
  return HullOf(std::min(lower, upper), upper);
}

BnbResult EncloseLipf(const Problem& p, double R, const BnbOptions& options, bool* u_independent) {
  const int n = p.n();
  // When the interval Jacobian over the whole ball does not change between all of U and the
  // centre of U, df/dx does not depend on u (ENDI, E1-E4): bisecting U would only multiply the
  // boxes. The search then runs over the ball alone with U kept whole in every evaluation
  // (rigorous in either case; only the choice of the bisected coordinates depends on this test).
  const IVec Ub = InputBox(p);
  IVec Uc(p.m());
  for (int j = 0; j < p.m(); ++j) Uc[j] = Interval(Mid(Ub[j]));
  const IVec ball = Region::Ball(n, R).box;
  const IMat Jall = p.JacobianFx(ball, Ub), Jmid = p.JacobianFx(ball, Uc);
  bool u_free = Jall.rows() == Jmid.rows() && Jall.cols() == Jmid.cols();
  for (int i = 0; u_free && i < Jall.rows(); ++i)
    for (int j = 0; u_free && j < Jall.cols(); ++j)
      u_free = Jall(i, j).lower() == Jmid(i, j).lower() && Jall(i, j).upper() == Jmid(i, j).upper();
  if (u_independent) *u_independent = u_free;
  Objective f;
  if (u_free) {
    f.enclose = [&p, Ub](const IVec& b) { return SpectralNormBound(p.JacobianFx(b, Ub)); };
  } else {
    f.enclose = [&p, n](const IVec& b) {
      return SpectralNormBound(p.JacobianFx(b.head(n), b.tail(b.size() - n)));
    };
  }
  return Maximize(f, u_free ? Region::Ball(n, R) : Region::Ball(n, R, p.input_box()), options);
}

double SstarLowerBound(const Problem& p, double S, double seconds, bool* clock_stopped) {
  const int n = p.n();
  const double end = NowSeconds() + seconds;
  std::mt19937_64 gen(kEarlySearchSeed + 1);
  std::normal_distribution<double> n01;
  const auto direction = [&] {
    Vec d(n);
    do {
      for (int i = 0; i < n; ++i) d[i] = n01(gen);
    } while (!(d.norm() > 0.0));
    return Vec(d / d.norm());
  };
  // Lhat >= L at points of the sphere of radius S (and its inside).
  const Region ball = Region::Ball(n, S);
  double tau = -kInf;
  bool cut = false;
  const auto time_left = [&] {
    if (NowSeconds() < end) return true;
    cut = true;
    return false;
  };
  for (int k = 0; k < 50 * n && time_left(); ++k) {
    Vec y = direction() * (S * (1.0 - 1e-12));
    if (!ball.CertainlyContains(y)) continue;
    tau = std::max(tau, p.EncloseL(PointBox(y)).lower());
  }
  if (clock_stopped) *clock_stopped = cut;
  if (!std::isfinite(tau)) return S;
  double best = S;
  for (int k = 0; k < 20 * n && time_left(); ++k) {
    const Vec d = direction();
    double lo = 0.0, hi = 64.0 * S;
    if (p.L(hi * d) <= tau) continue;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (p.L(mid * d) <= tau) lo = mid;
      else hi = mid;
    }
    const Vec z = d * (lo * (1.0 - 1e-9));
    if (!(p.EncloseL(PointBox(z)).upper() <= tau)) continue;
    Interval q(0.0);
    for (int i = 0; i < n; ++i) q += Square(Interval(z[i]));
    best = std::max(best, sqrt(q).lower());
  }
  if (clock_stopped) *clock_stopped = cut;
  return best;
}

ExteriorCheck SublevelSetMissesExterior(const Problem& p, double R, double tau, long max_boxes, double seconds) {
  const int n = p.n();
  ExteriorCheck out;
  const double end = NowSeconds() + seconds;
  // |x| >= R implies max_i |x_i| >= R / sqrt(n) >= c.
  const double c = (Interval(R) / sqrt(Interval(static_cast<double>(n)))).lower();
  if (!(c > 0.0) || !std::isfinite(c) || std::isnan(tau)) {
    out.reason = "invalid radius or level";
    return out;
  }
  struct Node {
    IVec box;
    int depth;
  };
  std::vector<Node> stack;
  for (int i = 0; i < n; ++i)
    for (const bool positive : {true, false}) {
      IVec b(n);
      for (int j = 0; j < n; ++j) b[j] = Interval(-kInf, kInf, true);
      b[i] = positive ? Interval(c, kInf, true) : Interval(-kInf, -c, true);
      stack.push_back({b, 0});
    }
  // Where a side is cut: half-lines geometrically, the line at 0, bounded sides at the midpoint;
  // nullopt when the side cannot be cut (too narrow, or the cut would overflow).
  const auto cut = [](const Interval& x) -> std::optional<double> {
    const double lo = x.lower(), hi = x.upper();
    double at;
    if (std::isinf(lo) && std::isinf(hi)) at = 0.0;
    else if (std::isinf(hi)) at = lo < 0.0 ? 0.0 : std::max(2.0 * lo, lo + 1.0);
    else if (std::isinf(lo)) at = hi > 0.0 ? 0.0 : std::min(2.0 * hi, hi - 1.0);
    else if (hi - lo > 1e-12 * std::max(1.0, std::max(std::abs(lo), std::abs(hi)))) at = Mid(x);
    else return std::nullopt;
    if (!std::isfinite(at) || !(lo < at && at < hi)) return std::nullopt;
    return at;
  };
  const auto finite_point = [](const IVec& b) {
    Vec z(b.size());
    for (int i = 0; i < b.size(); ++i) {
      const double lo = b[i].lower(), hi = b[i].upper();
      z[i] = std::isfinite(lo) && std::isfinite(hi) ? Mid(b[i]) : (std::isfinite(lo) ? lo : (std::isfinite(hi) ? hi : 0.0));
    }
    return z;
  };
  while (!stack.empty()) {
    if (out.boxes >= max_boxes) {
      out.reason = "box budget of " + std::to_string(max_boxes) + " exhausted";
      return out;
    }
    if (NowSeconds() > end) {
      out.reason = "time budget exhausted";
      return out;
    }
    Node node = std::move(stack.back());
    stack.pop_back();
    ++out.boxes;
    const Interval e = p.EncloseL(node.box);
    if (!IsEmpty(e) && e.lower() > tau) continue;
    const Vec z = finite_point(node.box);
    const Interval Lz = p.EncloseL(PointBox(z));
    if (!IsEmpty(Lz) && Lz.upper() <= tau) {
      out.point = z;
      out.reason = "a point with L <= tau found";
      return out;
    }
    std::optional<double> at;
    int k = 0;
    for (int t = 0; t < n && !at; ++t) {
      k = (node.depth + t) % n;
      at = cut(node.box[k]);
    }
    if (!at) {
      out.reason = "a box could not be cut further";
      return out;
    }
    Node left{node.box, node.depth + 1}, right{std::move(node.box), node.depth + 1};
    left.box[k] = Interval(right.box[k].lower(), *at, true);
    right.box[k] = Interval(*at, right.box[k].upper(), true);
    stack.push_back(std::move(left));
    stack.push_back(std::move(right));
  }
  out.proven = true;
  return out;
}

Interval EncloseDecayRate(const Problem& p, const IVec& box) { return EncloseDecayRateOnBox(p, box); }

namespace {

/// Shares of QuantityOptions::budget_seconds, in one place. The two sampling passes before the
/// searches take fixed fractions of the whole budget; each search then gets its fraction of the
/// time still left, in proportion to the fractions of the searches not yet run (DeadlineShare), so
/// that time left over by a search that converged early goes to the later ones and no search can
/// take the budget of those after it.
constexpr double kShareSstarLowerBound = 0.05, kShareEarlySearch = 0.2;
struct SearchShare {
  const char* phase;
  double fraction;
};
constexpr SearchShare kSearchShares[] = {{"Lhat", 0.15}, {"Sstar", 0.2},  {"Lhatstar", 0.08},
                                         {"LipL", 0.08}, {"Lipf", 0.05},  {"Mtilde", 0.05},
                                         {"lhat", 0.08}, {"sstar", 0.1}, {"wbar", 0.25}};

/// The counterexample sampling pass (early search, wbar): states with a direction uniform on the
/// sphere and the radius uniform in [lo, hi], kept when certainly in the region; the first whose
/// interval re-check over all of U gives min_u D_{f(x,u)} L(x) >= 0 is a counterexample. The
/// generator and the distributions persist across calls (one seeded stream per pass).
class CounterexampleSampler {
 public:
  explicit CounterexampleSampler(unsigned long long seed) : gen_(seed) {}
  /// At most `count` states; `before_deadline` is asked before each one (false: stop).
  std::optional<DecayViolation> Search(const Problem& p, double lo, double hi, const Region& region, int count,
                                       const std::function<bool()>& before_deadline, const std::string& why) {
    const int n = p.n();
    for (int k = 0; k < count; ++k) {
      if (!before_deadline()) break;
      Vec x(n);
      for (int i = 0; i < n; ++i) x[i] = n01_(gen_);
      const double nx = x.norm();
      if (!(nx > 0.0)) continue;
      x *= (lo + (hi - lo) * u01_(gen_)) / nx;
      if (!region.CertainlyContains(x)) continue;
      const Interval d = p.EncloseDini(PointBox(x), InputBox(p));
      if (d.lower() >= 0.0) return DecayViolation{x, d, p.EncloseL(PointBox(x)), x.norm(), why};
    }
    return std::nullopt;
  }

 private:
  std::mt19937_64 gen_;
  std::normal_distribution<double> n01_;
  std::uniform_real_distribution<double> u01_;
};

/// The state the phases of one ComputeQuantities run share.
struct PipelineRun {
  PipelineRun(const Problem& problem, const QuantityOptions& options)
      : p(problem), o(options), n(problem.n()), Lobj(LObjective(problem)), U(problem.input_box()),
        t_start(NowSeconds()) {
    for (const SearchShare& s : kSearchShares) pending += s.fraction;
  }
  const Problem& p;
  const QuantityOptions& o;
  const int n;
  const Objective Lobj;
  const std::vector<Interval> U;
  const double t_start;
  Quantities Q;
  double pending = 0.0;   ///< fractions of the searches not yet run
  double Sstar_lo = 0.0;  ///< certified lower bound of Sstar (early phase)
  double margin = 0.0;    ///< Rc = Rstar + margin (the Sstar phase)

  /// The seconds of the search `phase` (a name of kSearchShares), taken from what is left.
  double DeadlineShare(const char* phase) {
    double fraction = 0.0;
    for (const SearchShare& s : kSearchShares)
      if (std::string_view(s.phase) == phase) fraction = s.fraction;
    const double remaining = std::max(0.0, o.budget_seconds - (NowSeconds() - t_start));
    const double share = pending > fraction ? remaining * fraction / pending : remaining;
    pending = std::max(0.0, pending - fraction);
    return share;
  }
  /// Records the wall time of a phase begun at t0.
  void Phase(const std::string& name, double t0) { Q.phase_seconds.emplace_back(name, NowSeconds() - t0); }
};

/// 0. Early counterexample search on shat/2 <= |x| <= Sstar_lo, which lies inside the wbar annulus
/// sstar/2 <= |x| <= Rc whatever sstar <= shat and Rc >= Sstar >= Sstar_lo >= S turn out to be
/// (SstarLowerBound: points certified in the sublevel set {L <= Lhat}).
void EarlyCounterexampleSearch(PipelineRun& run) {
  const Problem& p = run.p;
  const QuantityOptions& o = run.o;
  const int n = run.n;
  Quantities& Q = run.Q;
  // 0. Early counterexample search on shat/2 <= |x| <= Sstar_lo, which lies inside the wbar
  //    annulus sstar/2 <= |x| <= Rc whatever sstar <= shat and Rc >= Sstar >= Sstar_lo >= S turn
  //    out to be (SstarLowerBound: points certified in the sublevel set {L <= Lhat}).
  const double t0 = NowSeconds();
  // Sstar >= Sstar_lo (a certified point of {L <= Lhat} at that norm): the early search may place
  // counterexamples up to it, so the Sstar search below starts there too.
  bool clock_cut = false;
  const double Sstar_lo = SstarLowerBound(p, o.S.lower(), kShareSstarLowerBound * o.budget_seconds, &clock_cut);
  run.Sstar_lo = Sstar_lo;
  if (clock_cut) Q.clock_stopped.push_back("Sstar lower bound");
  {
    const double inner = (o.s - o.ehat - o.qhat).upper() / 2.0;
    const double outer = std::max(o.S.lower(), Sstar_lo);
    // First B_S (the counterexample a user expects to see), then out to Sstar_lo.
    const double end = NowSeconds() + kShareEarlySearch * o.budget_seconds;
    bool early_cut = false;
    CounterexampleSampler sampler(kEarlySearchSeed);
    const auto before_end = [&] {
      if (NowSeconds() < end) return true;
      early_cut = true;
      return false;
    };
    for (const auto& [lo, hi] : {std::pair{inner, o.S.lower()}, std::pair{o.S.lower(), outer}}) {
      if (!(inner > 0.0 && lo < hi) || Q.violation) continue;
      const std::string why = hi > o.S.lower()
                                  ? "shat/2 <= |x| <= " + std::to_string(hi) +
                                        ", a certified lower bound of Sstar (a point of {L <= Lhat} at "
                                        "that norm)"
                                  : "shat/2 <= |x| <= S";
      const Region early = Region::Annulus(n, std::max(lo, inner * (1.0 + 1e-12)), hi);
      Q.violation = sampler.Search(p, lo, hi, early, 500 * n, before_end, why);
    }
    if (early_cut) Q.clock_stopped.push_back("counterexample search");
  }
  run.Phase("counterexample search", t0);
}

/// With QuantityOptions::stop_at_counterexample and a counterexample: every quantity "not run"
/// but wbar, bounded above at the counterexample. Returns true when the pipeline stops here.
bool StopAtCounterexample(PipelineRun& run) {
  const QuantityOptions& o = run.o;
  Quantities& Q = run.Q;
  if (o.stop_at_counterexample && Q.violation) {
    // Every quantity not run (Quantities::All() is in the order of QuantityTable()).
    const std::span<const QuantityInfo> table = QuantityTable();
    const std::vector<Quantity*> all = Q.All();
    for (std::size_t i = 0; i < all.size(); ++i) *all[i] = NewQuantity(table[i].id);
    Q.wbar.witness = Q.violation->x;
    Q.wbar.enclosure = HullOf(-kInf, -Q.violation->min_dini.lower());
    Q.wbar.stop = "counterexample";
    Q.wbar.stopped_by = BudgetStop::kConverged;
    Q.wbar.note = "w(x) <= -lo min_u D at the counterexample (the other quantities were not run)";
    return true;
  }
  return false;
}

/// 1. Lhat = sup over |x| <= S of L.
void ComputeLhat(PipelineRun& run) {
  const QuantityOptions& o = run.o;
  const int n = run.n;
  const Objective& Lobj = run.Lobj;
  Quantities& Q = run.Q;
  // 1. Lhat = sup_{|x| <= S} L.
  const double t0 = NowSeconds();
  Q.Lhat = NewQuantity("Lhat");
  {
    const BnbResult r =
        Maximize(Lobj, Region::Ball(n, o.S.upper()), SearchOptions(o, run.DeadlineShare("Lhat"), "Lhat"));
    Absorb(Q.Lhat, r);
    Q.Lhat.enclosure = r.enclosure;
    Q.Lhat.witness = r.witness;
    Q.Lhat.note = "sup of L over |x| <= S (branch and bound, centred form)";
  }
  run.Phase("Lhat", t0);
}

/// 2. Sstar and Sreach (docs/theory.md 2.3.1, 2.3.2).
void ComputeSstar(PipelineRun& run) {
  const Problem& p = run.p;
  const QuantityOptions& o = run.o;
  const int n = run.n;
  const Objective& Lobj = run.Lobj;
  Quantities& Q = run.Q;
  const double Sstar_lo = run.Sstar_lo;
  // 2. Sstar = sup{|x| : L(x) <= Lhat} (docs/theory.md 2.3.1): the smallest R found with L > Lhat.hi
  //    on the shell R <= |x| <= R + shell, then proven on all of |x| >= R + shell.
  const double t0 = NowSeconds();
  const double default_margin = (o.ehat + o.qhat).upper();
  const double margin = o.margin ? *o.margin : default_margin;
  run.margin = margin;
  Q.shell = margin > 0.0 ? margin : default_margin;
  if (!(Q.shell > 0.0)) Q.shell = o.s.upper();
  Q.Sstar = NewQuantity("Sstar");
  Q.Sreach = NewQuantity("Sreach");
  Q.Sreach.note =
      "a radius R >= max(S, Sstar_lo) with inf L > Lhat proven on the shell R <= |x| <= R + margin: samples "
      "from {L <= Lhat} stay in B_R (docs/theory.md 2.3.2)";
  Q.Sstar.note =
      "upper end: inf L > Lhat proven on the shell R <= |x| <= R + margin, on the annulus out to the "
      "outer search radius and beyond it; lower end: a point proven in {L <= Lhat}";
  const double sstar_share = run.DeadlineShare("Sstar");
  if (Q.Lhat.ok()) {
    const double tau = Q.Lhat.enclosure.upper();
    // Lhat >= Lhat.lo (attained in B_S): a point z with L(z) <= Lhat.lo proves Sstar >= |z|, and so
    // do S (B_S lies in {L <= Lhat}) and Sstar_lo.
    const double tau_lo = Q.Lhat.enclosure.lower();
    double proven_lo = std::max(o.S.lower(), Sstar_lo);
    const auto prove_in_sublevel = [&](const Vec& z, const Interval& Lz) {
      if (!IsEmpty(Lz) && Lz.upper() <= tau_lo) proven_lo = std::max(proven_lo, NormOf(z).lower());
    };
    const double phase_end = NowSeconds() + sstar_share;
    std::optional<Vec> below;  // a point found with L <= tau (witness of a refuted shell)
    const auto shell_above = [&](double R) {
      BnbOptions bo = SearchOptions(o, std::max(1e-3, phase_end - NowSeconds()), "Sstar");
      bo.threshold = tau;
      bo.rel_tol = 0.1 * o.tol;  // decide rather than stop at the gap of a near-threshold shell
      // The outer radius rounded up: the proven shell is at least `shell` wide (the "Sstar shell"
      // finding compares one step with `shell`; docs/theory.md 2.3.2).
      const BnbResult r = Minimize(Lobj, Region::Annulus(n, R, (Interval(R) + Interval(Q.shell)).upper()), bo);
      Absorb(Q.Sstar, r);
      if (r.witness && r.witness_value.upper() <= tau) {
        prove_in_sublevel(*r.witness, r.witness_value);
        if (!below || r.witness->norm() > below->norm()) below = r.witness;
      }
      return r.enclosure.lower() > tau && !r.nan_seen;
    };
    // No shell below Sstar_lo may count: docs/theory.md 2.3's Sstar is sup{|x| : L(x) <= Lhat}, and a
    // shell that a far part of the sublevel set lies beyond would give a radius below it.
    const double R_first = std::max(o.S.upper(), Sstar_lo);
    const double R_outer = 64.0 * R_first;  // outer search radius
    double R_start = R_first;
    // Sreach = inf{R >= R_reach_lo : L > Lhat.hi on R <= |x| <= R + shell} (docs/theory.md 2.3.2).
    const double R_reach_lo = std::max(o.S.lower(), Sstar_lo);
    double R_fail = std::max(o.S.lower(), Sstar_lo);
    double R_ok = kInf;
    bool enclosed = false;
    std::string failure;
    // Each round ends with R_ok proven, or with a point of {L <= tau} beyond it (then the next round
    // starts from its norm: a far part of the sublevel set), or with a failure.
    for (int round = 0; round < 16 && !enclosed && failure.empty(); ++round) {
      R_ok = kInf;
      for (double R = R_start; R <= 64.0 * R_start && BeforeDeadline(phase_end, Q.Sstar); R *= 1.25) {
        if (shell_above(R)) {
          R_ok = R;
          break;
        }
        R_fail = R;
      }
      if (!std::isfinite(R_ok)) {
        failure = "no shell with L > Lhat found within the budget (from " + std::to_string(R_start) +
                  " up to 64 times it)";
        break;
      }
      // Guess and verify: the double estimate of the sublevel radius from the best point below tau,
      // raised by half the tolerance, is usually certified at once, which saves the many
      // bisection steps whose shells lie just above the true radius (the costly ones).
      if (below && BeforeDeadline(phase_end, Q.Sstar)) {
        const Vec far = SublevelFarPoint(p, *below, tau, R_ok);
        const double guess = far.norm() * (1.0 + 0.5 * o.tol);
        if (guess > R_fail && guess < R_ok && shell_above(guess)) R_ok = guess;
        const double r_far = NormOf(far).lower();
        const Interval L_far = p.EncloseL(PointBox(far));
        prove_in_sublevel(far, L_far);
        if (r_far > R_fail && r_far < R_ok && L_far.upper() <= tau) R_fail = r_far;
      }
      while (R_ok - R_fail > o.tol * R_ok && BeforeDeadline(phase_end, Q.Sstar)) {
        const double mid = 0.5 * (R_fail + R_ok);
        if (shell_above(mid)) R_ok = mid;
        else R_fail = mid;
      }
      // The first shell proven is Sreach (docs/theory.md 2.3.2): what the certificate needs when
      // the rest of the exterior cannot be proven.
      if (!Q.Sreach.ok()) {
        Q.Sreach.enclosure = HullOf(std::min(R_reach_lo, R_ok), R_ok);
        Q.Sreach.boxes = Q.Sstar.boxes;
        Q.Sreach.stop = "decided";
        Q.Sreach.stopped_by = Q.Sstar.stopped_by;
      }
      // The shell is proven; now all of |x| >= R_ok + shell: the annulus out to R_outer, then the
      // exterior beyond it.
      const double far_inner = (Interval(R_ok) + Interval(Q.shell)).upper();  // the shell's outer radius
      // The radius search above runs to the end of the phase; the proof of the annulus and the
      // exterior gets what is left, at least a quarter of the phase's share (taken from the later
      // phases; on E5 it needs about a tenth).
      const double proof_end = std::max(phase_end, NowSeconds() + 0.25 * sstar_share);
      std::optional<Vec> beyond;
      if (far_inner < R_outer) {
        BnbOptions bo = SearchOptions(o, std::max(1e-3, proof_end - NowSeconds()), "Sstar");
        bo.threshold = tau;
        bo.rel_tol = 0.1 * o.tol;
        const BnbResult r = Minimize(Lobj, Region::Annulus(n, far_inner, R_outer), bo);
        Absorb(Q.Sstar, r);
        if (r.witness && r.witness_value.upper() <= tau) {
          beyond = r.witness;
        } else if (!(r.enclosure.lower() > tau && !r.nan_seen)) {
          failure = "L > Lhat not proven on " + std::to_string(far_inner) + " <= |x| <= " +
                    std::to_string(R_outer) + " (" + ToString(r.stop) + ")";
        }
      }
      if (!beyond && failure.empty()) {
        const double R_ext = std::max(R_outer, far_inner);
        const ExteriorCheck ext = SublevelSetMissesExterior(
            p, R_ext, tau, std::min(o.max_boxes, kSstarExteriorMaxBoxes), std::max(1e-3, proof_end - NowSeconds()));
        Q.Sstar.boxes += ext.boxes;
        if (ext.proven) enclosed = true;
        else if (ext.point) beyond = ext.point;
        else failure = "L > Lhat not proven on |x| >= " + std::to_string(R_ext) + " (" + ext.reason + ")";
      }
      if (beyond) {
        prove_in_sublevel(*beyond, p.EncloseL(PointBox(*beyond)));
        below = beyond;
        R_fail = std::max(R_fail, NormOf(*beyond).lower());
        R_start = std::max(R_ok, NormOf(*beyond).upper());
      }
    }
    if (enclosed) {
      Q.Sstar.enclosure = HullOf(std::min(proven_lo, R_ok), R_ok);
    } else {
      Q.problems.push_back("Sstar: " + (failure.empty() ? std::string("a part of {L <= Lhat} beyond every radius tried")
                                                        : failure));
    }
  }
  run.Phase("Sstar", t0);
}

/// The radius the certificate stands on (Rstar: Sstar, else Sreach) and Rc = Rstar + margin.
void ChooseRstar(PipelineRun& run) {
  Quantities& Q = run.Q;
  const double margin = run.margin;
  // The certificate stands on Sstar when it is enclosed, else on Sreach (docs/theory.md 2.3.2).
  Q.Lhatstar = NewQuantity("Lhatstar");
  if (Q.Sstar.ok()) {
    Q.Rstar = Q.Sstar.enclosure.upper();
    Q.Sreach.informational = true;
    Q.Lhatstar.note = "sup of L over |x| <= Sstar.hi";
  } else if (Q.Sreach.ok()) {
    Q.Rstar = Q.Sreach.enclosure.upper();
    Q.Sstar.informational = true;
    Q.Sstar.note += " (not enclosed: the certificate stands on Sreach, docs/theory.md 2.3.2)";
    Q.Lhatstar.note = "sup of L over |x| <= Sreach (Sstar not enclosed; docs/theory.md 2.3.2)";
  } else {
    Q.Rstar = kInf;
    Q.Lhatstar.note = "sup of L over |x| <= Sstar.hi";
  }
  const double Sstar_hi = Q.Rstar;
  Q.Rc = (Interval(Sstar_hi) + Interval(margin)).upper();
}

/// 3. Lhatstar = sup over |x| <= Rstar of L.
void ComputeLhatstar(PipelineRun& run) {
  const QuantityOptions& o = run.o;
  const int n = run.n;
  const Objective& Lobj = run.Lobj;
  Quantities& Q = run.Q;
  const double Sstar_hi = Q.Rstar;
  // 3. Lhatstar = sup_{|x| <= Rstar} L.
  const double t0 = NowSeconds();
  const double lhatstar_share = run.DeadlineShare("Lhatstar");
  if (std::isfinite(Q.Rstar)) {
    const BnbResult r = Maximize(Lobj, Region::Ball(n, Sstar_hi),
                                 SearchOptions(o, lhatstar_share, "Lhatstar"));
    Absorb(Q.Lhatstar, r);
    Q.Lhatstar.enclosure = r.enclosure;
    Q.Lhatstar.witness = r.witness;
  }
  run.Phase("Lhatstar", t0);
}

/// 4. LipL on B_Rc (Clarke bound over the pieces that can be active).
void ComputeLipL(PipelineRun& run) {
  const QuantityOptions& o = run.o;
  const Problem& p = run.p;
  const int n = run.n;
  Quantities& Q = run.Q;
  const bool have_Rc = std::isfinite(Q.Rc);
  // 4. LipL on B_Rc: max over possibly-active pieces of |grad_x G| (Clarke bound).
  const double t0 = NowSeconds();
  Q.LipL = NewQuantity("LipL");
  Q.LipL.note = "sup over |x| <= Rc of |grad_x G| over the pieces that can be active (Clarke)";
  const double lipl_share = run.DeadlineShare("LipL");
  if (have_Rc) {
    Objective f;
    f.enclose = [&p](const IVec& b) { return p.EncloseGradientNorm(b); };
    // Centred form where L is smooth with a Hessian: grad |g| = H g / |g| (second-order bounds at
    // the boundary sphere, where the maximiser set of E4's |grad L| = 2|x| is a whole circle).
    if (p.EncloseHessian(Region::Ball(n, Q.Rc).box)) {
      f.gradient = [&p, n](const IVec& b) -> IVec {
        const std::optional<IMat> H = p.EncloseHessian(b);
        const std::vector<IVec> gs = p.EncloseGradients(b);
        if (!H || gs.size() != 1) return IVec();
        const IVec& g = gs.front();
        Interval q(0.0);
        for (int i = 0; i < n; ++i) q += Square(g[i]);
        const Interval nrm = sqrt(q);
        if (!(nrm.lower() > 0.0)) return IVec();
        IVec r(n);
        for (int i = 0; i < n; ++i) {
          Interval s(0.0);
          for (int j = 0; j < n; ++j) s += (*H)(i, j) * g[j];
          r[i] = s / nrm;
        }
        return r;
      };
      Q.LipL.note += "; centred form with the Hessian of L";
    }
    const BnbResult r = Maximize(f, Region::Ball(n, Q.Rc), SearchOptions(o, lipl_share, "LipL"));
    Absorb(Q.LipL, r);
    Q.LipL.enclosure = r.enclosure;
    Q.LipL.witness = r.witness;
  }
  run.Phase("LipL", t0);
}

/// 5. Lipf on B_Rc x U.
void ComputeLipf(PipelineRun& run) {
  const QuantityOptions& o = run.o;
  const Problem& p = run.p;
  const std::vector<Interval>& U = run.U;
  Quantities& Q = run.Q;
  const bool have_Rc = std::isfinite(Q.Rc);
  // 5. Lipf = sup over B_Rc x U of the spectral norm of df/dx.
  const double t0 = NowSeconds();
  Q.Lipf = NewQuantity("Lipf");
  Q.Lipf.note = "sup over |x| <= Rc, u in U of the spectral norm of df/dx";
  const double lipf_share = run.DeadlineShare("Lipf");
  if (have_Rc) {
    bool u_free = false;
    const BnbResult r = EncloseLipf(p, Q.Rc, SearchOptions(o, lipf_share, "Lipf"), &u_free);
    if (u_free) Q.Lipf.note += " (df/dx found independent of u: U kept whole, not bisected)";
    Absorb(Q.Lipf, r);
    Q.Lipf.enclosure = r.enclosure;
    Q.Lipf.witness = r.witness;
  }
  run.Phase("Lipf", t0);
}

/// 6. Mtilde on B_Rc x U.
void ComputeMtilde(PipelineRun& run) {
  const QuantityOptions& o = run.o;
  const Problem& p = run.p;
  const int n = run.n;
  const std::vector<Interval>& U = run.U;
  Quantities& Q = run.Q;
  const bool have_Rc = std::isfinite(Q.Rc);
  // 6. Mtilde = sup over B_Rc x U of |f|.
  const double t0 = NowSeconds();
  Q.Mtilde = NewQuantity("Mtilde");
  Q.Mtilde.note = "sup over |x| <= Rc, u in U of |f(x, u)|";
  const double mtilde_share = run.DeadlineShare("Mtilde");
  if (have_Rc) {
    Objective f;
    f.enclose = [&p, n](const IVec& b) {
      const IVec v = p.F(IVec(b.head(n)), IVec(b.tail(b.size() - n)));
      Interval q(0.0);
      for (int i = 0; i < v.size(); ++i) q += Square(v[i]);
      return sqrt(q);
    };
    // Centred form when df/du is available: grad |f| = (Jx^T f, Ju^T f) / |f|.
    if (p.JacobianFu(Region::Ball(n, Q.Rc).box, InputBox(p))) {
      f.gradient = [&p, n](const IVec& b) -> IVec {
        const IVec x = b.head(n), u = b.tail(b.size() - n);
        const std::optional<IMat> Ju = p.JacobianFu(x, u);
        if (!Ju) return IVec();
        const IVec v = p.F(x, u);
        const IMat Jx = p.JacobianFx(x, u);
        Interval q(0.0);
        for (int i = 0; i < v.size(); ++i) q += Square(v[i]);
        const Interval nrm = sqrt(q);
        if (!(nrm.lower() > 0.0)) return IVec();
        IVec r(b.size());
        for (int j = 0; j < b.size(); ++j) {
          Interval s(0.0);
          for (int i = 0; i < n; ++i) s += (j < n ? Jx(i, j) : (*Ju)(i, j - n)) * v[i];
          r[j] = s / nrm;
        }
        return r;
      };
      Q.Mtilde.note += " (centred form with df/dx and df/du)";
    }
    const BnbResult r =
        Maximize(f, Region::Ball(n, Q.Rc, U), SearchOptions(o, mtilde_share, "Mtilde"));
    Absorb(Q.Mtilde, r);
    Q.Mtilde.enclosure = r.enclosure;
    Q.Mtilde.witness = r.witness;
  }
  run.Phase("Mtilde", t0);
}

/// 7. shat = s - ehat - qhat.
void ComputeShat(PipelineRun& run) {
  const QuantityOptions& o = run.o;
  Quantities& Q = run.Q;
  // 7. shat = s - ehat - qhat (E10: the seed writes >= 0; > 0 is needed).
  Q.shat = NewQuantity("shat");
  Q.shat.enclosure = o.s - o.ehat - o.qhat;
  Q.shat.stop = "exact";
  Q.shat.stopped_by = BudgetStop::kConverged;
  Q.shat.note = "s - ehat - qhat (E10)";
  if (!(Q.shat.enclosure.lower() > 0.0)) Q.problems.push_back("shat = s - ehat - qhat is not > 0");
}

/// 8. lhat = inf over shat <= |x| <= Rc of L.
void ComputeLhatLower(PipelineRun& run) {
  const QuantityOptions& o = run.o;
  const int n = run.n;
  const Objective& Lobj = run.Lobj;
  Quantities& Q = run.Q;
  const bool have_Rc = std::isfinite(Q.Rc);
  // 8. lhat = inf over shat <= |x| <= Rc of L.
  const double t0 = NowSeconds();
  Q.lhat = NewQuantity("lhat");
  Q.lhat.note = "inf of L over shat.lo <= |x| <= Rc (alpha1(shat) within the constants ball)";
  const double lhat_share = run.DeadlineShare("lhat");
  if (have_Rc && Q.shat.enclosure.lower() > 0.0 && Q.shat.enclosure.lower() < Q.Rc) {
    const BnbResult r = Minimize(Lobj, Region::Annulus(n, Q.shat.enclosure.lower(), Q.Rc),
                                 SearchOptions(o, lhat_share, "lhat"));
    Absorb(Q.lhat, r);
    Q.lhat.enclosure = r.enclosure;
    Q.lhat.witness = r.witness;
  }
  run.Phase("lhat", t0);
}

/// 9. sstar: the core radius.
void ComputeSstarCore(PipelineRun& run) {
  const QuantityOptions& o = run.o;
  const int n = run.n;
  const Objective& Lobj = run.Lobj;
  Quantities& Q = run.Q;
  // 9. sstar = largest rho with sup_{|x| <= rho} L < lhat.lo / 4.
  const double t0 = NowSeconds();
  Q.sstar = NewQuantity("sstar");
  Q.sstar.note = "largest rho found with sup of L over |x| <= rho below lhat.lo / 4";
  const double sstar_share2 = run.DeadlineShare("sstar");
  if (Q.lhat.ok() && Q.lhat.enclosure.lower() > 0.0) {
    const double tau = (Interval(Q.lhat.enclosure.lower()) / Interval(4.0)).lower();
    const double phase_end = NowSeconds() + sstar_share2;
    const auto ball_below = [&](double rho) {
      BnbOptions bo = SearchOptions(o, std::max(1e-3, phase_end - NowSeconds()), "sstar");
      bo.threshold = tau;
      bo.rel_tol = 0.1 * o.tol;  // decide rather than stop at the gap of a near-threshold ball
      const BnbResult r = Maximize(Lobj, Region::Ball(n, rho), bo);
      Absorb(Q.sstar, r);
      return r.enclosure.upper() < tau && !r.nan_seen;
    };
    double rho_ok = 0.0;
    double rho_fail = Q.shat.enclosure.lower();
    if (ball_below(rho_fail)) {
      rho_ok = rho_fail;
    } else {
      while (rho_fail - rho_ok > o.tol * rho_fail && BeforeDeadline(phase_end, Q.sstar)) {
        const double mid = rho_ok > 0.0 ? 0.5 * (rho_ok + rho_fail) : 0.5 * rho_fail;
        if (ball_below(mid)) rho_ok = mid;
        else rho_fail = mid;
      }
    }
    if (rho_ok > 0.0) Q.sstar.enclosure = HullOf(rho_ok, rho_fail);
    else Q.problems.push_back("sstar: no ball with L < lhat/4 certified within the budget");
  }
  run.Phase("sstar", t0);
}

/// 10. wbar = inf over sstar/2 <= |x| <= Rc of w, with the counterexample sampling pass.
void ComputeWbar(PipelineRun& run) {
  const QuantityOptions& o = run.o;
  const Problem& p = run.p;
  const int n = run.n;
  const std::vector<Interval>& U = run.U;
  Quantities& Q = run.Q;
  const bool have_Rc = std::isfinite(Q.Rc);
  // 10. wbar = inf over sstar/2 <= |x| <= Rc of w.
  const double t0 = NowSeconds();
  Q.wbar = NewQuantity("wbar");
  Q.wbar.note =
      "inf of w(x) = -min_u D_{f(x,u)} L(x) over sstar.lo/2 <= |x| <= Rc (E1); lower end from "
      "inputs chosen per box, upper end from the enclosure over all of U";
  const double wbar_share = run.DeadlineShare("wbar");
  if (have_Rc && Q.sstar.ok()) {
    const double inner = (Interval(Q.sstar.enclosure.lower()) / Interval(2.0)).lower();
    const Region annulus = Region::Annulus(n, inner, Q.Rc);
    const double phase_end = NowSeconds() + wbar_share;
    // Sampling pass for counterexample candidates (radius uniform in [inner, Rc]).
    CounterexampleSampler sampler(kWbarSamplingSeed);
    if (!Q.violation)
      Q.violation = sampler.Search(p, inner, Q.Rc, annulus, 400 * n,
                                   [&] { return BeforeDeadline(phase_end, Q.wbar); }, "sstar/2 <= |x| <= Rc");
    if (!Q.violation) {
      BnbOptions bo = SearchOptions(o, std::max(1e-3, phase_end - NowSeconds()), "wbar");
      bo.stop_at_point = 0.0;  // a state with w <= 0 refutes (wbar > 0 is needed)
      const BnbResult r = MinimizeDecayRate(p, inner, Q.Rc, bo);  // bounds/decay.h
      Absorb(Q.wbar, r);
      Q.wbar.enclosure = r.enclosure;
      Q.wbar.witness = r.witness;
      if (r.witness && r.witness_value.upper() <= 0.0) {
        const Interval d = p.EncloseDini(PointBox(*r.witness), InputBox(p));
        if (d.lower() >= 0.0)
          Q.violation = DecayViolation{*r.witness, d, p.EncloseL(PointBox(*r.witness)), r.witness->norm(),
                                       "sstar/2 <= |x| <= Rc"};
      }
    }
    if (Q.violation) {
      Q.wbar.witness = Q.violation->x;
      // w(x) <= -lo D <= 0 at the counterexample, so wbar <= 0.
      Q.wbar.enclosure = HullOf(std::min(Q.wbar.ok() ? Q.wbar.enclosure.lower() : -kInf,
                                         -Q.violation->min_dini.lower()),
                                -Q.violation->min_dini.lower());
      if (Q.wbar.stop == "not run") Q.wbar.stop = "counterexample";
      Q.wbar.stopped_by = Worse(Q.wbar.stopped_by, BudgetStop::kConverged);
    }
  }
  run.Phase("wbar", t0);
}

}  // namespace

Quantities ComputeQuantities(const Problem& p, const QuantityOptions& o) {
  for (const Interval* v : {&o.S, &o.s, &o.ehat, &o.qhat})
    if (!IsFinite(*v)) throw std::invalid_argument("ComputeQuantities: non-finite input");
  if (!(o.S.lower() > 0.0)) throw std::invalid_argument("ComputeQuantities: S must be > 0");
  if (!(o.s.lower() > 0.0)) throw std::invalid_argument("ComputeQuantities: s must be > 0");
  if (o.ehat.lower() < 0.0 || o.qhat.lower() < 0.0)
    throw std::invalid_argument("ComputeQuantities: ehat and qhat must be >= 0");
  PipelineRun run(p, o);
  EarlyCounterexampleSearch(run);
  if (StopAtCounterexample(run)) return run.Q;
  ComputeLhat(run);
  ComputeSstar(run);
  ChooseRstar(run);
  ComputeLhatstar(run);
  ComputeLipL(run);
  ComputeLipf(run);
  ComputeMtilde(run);
  ComputeShat(run);
  ComputeLhatLower(run);
  ComputeSstarCore(run);
  ComputeWbar(run);
  Quantities& Q = run.Q;
  for (const Quantity* q : Q.All())
    if (!q->ok() && q->stop != "not run" && !q->informational)
      Q.problems.push_back(q->name + ": enclosure not finite (" + q->stop + ")");
  return Q;
}

}  // namespace fbv::bounds

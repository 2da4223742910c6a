#include "bounds/branch_and_bound.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

#include "bounds/progress.h"

namespace fbv::bounds {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The geometric tests below run in FastInterval inside one UpwardScope each: one rounding-mode
// switch per call instead of one per operation (the switches were half of the instructions of a
// branch and bound over a closed-form model, measured with callgrind).
using F = FastInterval;

/// sum_{i < k} b_i^2. @pre an UpwardScope is alive.
F SumSquaresFast(const IVec& b, int k) {
  F q(0.0);
  for (int i = 0; i < k; ++i) q += boost::numeric::square(ToFast(b[i]));
  return q;
}

Interval SumSquares(const IVec& b, int k) {
  UpwardScope upward;
  return ToInterval(SumSquaresFast(b, k));
}

/// r^2. @pre an UpwardScope is alive.
F SquareOfFast(double r) { return boost::numeric::square(F(r)); }

Interval SquareOf(double r) { return Square(Interval(r)); }

struct Node {
  IVec box;
  double upper = kInf;
};

struct NodeLess {
  bool operator()(const Node& a, const Node& b) const { return a.upper < b.upper; }
};

/// One evaluated box: its upper bound and, when found, a point of the region with its value.
struct Evaluated {
  Node node;
  bool meets = true;
  bool nan = false;
  std::optional<Vec> point;
  Interval point_value{0.0};
};

/// sup over {x in box and region} of <gc, x - c>, rigorous upper end.
double LinearSup(const Vec& gc, const Vec& c, const IVec& X, const Region& region) {
  UpwardScope upward;
  const int d = static_cast<int>(X.size());
  F box_part(0.0);
  for (int i = 0; i < d; ++i) box_part += F(gc[i]) * (ToFast(X[i]) - F(c[i]));
  double best = box_part.upper();
  if (region.kind == Region::Kind::kBox) return best;
  const int k = region.ball_dims;
  F rest(0.0);
  for (int i = k; i < d; ++i) rest += F(gc[i]) * (ToFast(X[i]) - F(c[i]));
  F gb2(0.0), gbc(0.0);
  for (int i = 0; i < k; ++i) {
    gb2 += boost::numeric::square(F(gc[i]));
    gbc += F(gc[i]) * F(c[i]);
  }
  // The box's part of the region lies in the ball |x| <= outer: sup <g, x> = outer |g|.
  const F ball = F(region.outer) * sqrt(gb2) - gbc + rest;
  if (IsFinite(ball)) best = std::min(best, ball.upper());
  if (region.kind != Region::Kind::kAnnulus || region.inner <= 0.0) return best;
  // Inner sphere: with v = c (ball part), {|x| >= inner} within the box lies in the half-space
  // x.v >= t0, t0 = sqrt(|v|^2 (inner^2 - P2)), P2 >= |x - (x.v) v/|v|^2|^2 over the box.
  F xv(0.0), v2(0.0);
  for (int i = 0; i < k; ++i) {
    xv += ToFast(X[i]) * F(c[i]);
    v2 += boost::numeric::square(F(c[i]));
  }
  const F cv = v2;
  if (!(xv.lower() > 0.0) || !(v2.lower() > 0.0)) return best;
  F P2(0.0);
  for (int i = 0; i < k; ++i) P2 += boost::numeric::square(ToFast(X[i]) - xv * F(c[i]) / v2);
  const F t0sq = v2 * (SquareOfFast(region.inner) - P2);
  if (!(t0sq.lower() > 0.0)) return best;
  const double t0 = sqrt(F(t0sq.lower())).lower();
  // g_ball = a v + g_perp.
  F gv(0.0);
  for (int i = 0; i < k; ++i) gv += F(gc[i]) * F(c[i]);
  const F a = gv / v2;
  if (!(a.upper() <= 0.0)) return best;
  F perp(0.0);
  for (int i = 0; i < k; ++i) perp += (F(gc[i]) - a * F(c[i])) * (ToFast(X[i]) - F(c[i]));
  const F half = a * (F(t0) - cv) + perp + rest;
  if (IsFinite(half)) best = std::min(best, half.upper());
  return best;
}

/// A point of the region near c (radial projection), or nullopt.
std::optional<Vec> ProjectIntoRegion(Vec p, const Region& region) {
  if (region.CertainlyContains(p)) return p;
  if (region.kind == Region::Kind::kBox) return std::nullopt;
  const int k = region.ball_dims;
  double nrm = p.head(k).norm();
  if (nrm == 0.0) {
    if (region.inner <= 0.0) return std::nullopt;
    p[0] = region.inner;
    nrm = region.inner;
  }
  double target = nrm;
  if (nrm > region.outer) target = region.outer;
  if (region.kind == Region::Kind::kAnnulus && nrm < region.inner) target = region.inner;
  const double shrink = nrm > region.outer ? 1.0 - 1e-13 : 1.0 + 1e-13;
  for (int attempt = 0; attempt < 3; ++attempt) {
    Vec q = p;
    q.head(k) *= target / nrm;
    if (region.CertainlyContains(q)) return q;
    target *= shrink;
  }
  return std::nullopt;
}

Evaluated EvaluateBox(const Objective& f, const Region& region, const IVec& X, bool mean_value) {
  Evaluated e;
  e.node.box = X;
  if (!region.PossiblyMeets(X)) {
    e.meets = false;
    return e;
  }
  const int d = static_cast<int>(X.size());
  Vec c(d);
  for (int i = 0; i < d; ++i) c[i] = Mid(X[i]);
  const auto at_point = [&](const Vec& p) {
    if (f.at_point) return f.at_point(p);
    IVec pb(d);
    for (int i = 0; i < d; ++i) pb[i] = Interval(p[i]);
    return f.enclose(pb);
  };
  const Interval natural = f.enclose(X);
  double upper = kInf;
  if (IsEmpty(natural)) e.nan = true;
  else upper = natural.upper();
  std::optional<Interval> fc_memo;  // f at the centre, reused for the point value
  std::optional<Vec> ascent;        // mid of the gradient enclosure, when finite
  if (mean_value && f.gradient) {
    const IVec G = f.gradient(X);
    const Interval fc = at_point(c);
    fc_memo = fc;
    bool ok = G.size() == d && IsFinite(fc);
    for (int i = 0; ok && i < d; ++i) ok = IsFinite(G[i]);
    if (ok) {
      Vec gc(d);
      for (int i = 0; i < d; ++i) gc[i] = Mid(G[i]);
      ascent = gc;
      const double lin = LinearSup(gc, c, X, region);
      UpwardScope upward;
      F mv = F(fc.upper()) + F(lin);
      for (int i = 0; i < d; ++i) mv += (ToFast(G[i]) - F(gc[i])) * (ToFast(X[i]) - F(c[i]));
      if (std::isfinite(mv.upper())) upper = std::min(upper, mv.upper());
    }
  }
  e.node.upper = std::isnan(upper) ? kInf : upper;
  const auto try_point = [&](const Vec& q, bool memo) {
    auto p = ProjectIntoRegion(q, region);
    if (!p) return;
    const Interval v = memo && fc_memo && *p == c ? *fc_memo : at_point(*p);
    if (IsEmpty(v)) {
      e.nan = true;
    } else if (!e.point || v.lower() > e.point_value.lower()) {
      e.point = std::move(p);
      e.point_value = v;
    }
  };
  try_point(c, true);
  // A box that meets the outer (inner) sphere: also the centre's direction on that sphere. The
  // sup of a function increasing outward is on the sphere, where box centres never lie (ENDI's L
  // at (0, 0, S, 0, 0), the inf of L on the inner sphere of an annulus).
  // Coordinates outside the ball (the input box U of Mtilde): the sup of a function increasing
  // toward a face of U is on that face, where box centres never lie. Also the box's vertex in
  // those coordinates in the direction of the gradient (radially projected onto the outer sphere
  // in the ball coordinates when the box meets it).
  const int k_ball = region.kind == Region::Kind::kBox ? 0 : region.ball_dims;
  if (ascent && k_ball < d) {
    Vec y = c;
    for (int i = k_ball; i < d; ++i)
      if ((*ascent)[i] != 0.0) y[i] = (*ascent)[i] > 0.0 ? X[i].upper() : X[i].lower();
    if (k_ball > 0) {
      const double ry = y.head(k_ball).norm();
      if (ry > 0.0 && SumSquares(X, k_ball).upper() >= SquareOf(region.outer).lower())
        y.head(k_ball) *= region.outer / ry;
    }
    if (y != c) try_point(y, false);
  }
  if (region.kind != Region::Kind::kBox) {
    const int k = region.ball_dims;
    const double rc = c.head(k).norm();
    const Interval q = SumSquares(X, k);
    if (rc > 0.0 && q.upper() >= SquareOf(region.outer).lower() && rc != region.outer) {
      Vec y = c;
      y.head(k) *= region.outer / rc;
      try_point(y, false);
    }
    if (rc > 0.0 && region.kind == Region::Kind::kAnnulus && region.inner > 0.0 &&
        q.lower() <= SquareOf(region.inner).upper() && rc != region.inner) {
      Vec y = c;
      y.head(k) *= region.inner / rc;
      try_point(y, false);
    }
  }
  return e;
}

int WidestCoordinate(const IVec& X) {
  int best = 0;
  double w = -1.0;
  for (int i = 0; i < X.size(); ++i) {
    const double wi = Width(X[i]);
    if (wi > w) {
      w = wi;
      best = i;
    }
  }
  return best;
}

bool Gap(double lo, double hi, const BnbOptions& o) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return false;
  const double gap = hi - lo;
  return gap <= o.abs_tol || gap <= o.rel_tol * std::max(std::abs(lo), std::abs(hi));
}

}  // namespace

std::string ToString(BnbStop stop) {
  switch (stop) {
    case BnbStop::kConverged: return "converged";
    case BnbStop::kDecided: return "decided";
    case BnbStop::kBoxBudget: return "box-limit";
    case BnbStop::kTimeBudget: return "time-limit";
    case BnbStop::kNotBisectable: return "not-bisectable";
    case BnbStop::kEmptyRegion: return "empty-region";
  }
  return "unknown";
}

std::string ToString(BudgetStop stop) {
  switch (stop) {
    case BudgetStop::kNotRun: return "not run";
    case BudgetStop::kConverged: return "converged";
    case BudgetStop::kBoxes: return "boxes";
    case BudgetStop::kSeconds: return "seconds";
  }
  return "unknown";
}

BudgetStop BudgetOf(BnbStop stop) {
  if (stop == BnbStop::kBoxBudget) return BudgetStop::kBoxes;
  if (stop == BnbStop::kTimeBudget) return BudgetStop::kSeconds;
  return BudgetStop::kConverged;
}

BudgetStop Worse(BudgetStop a, BudgetStop b) { return static_cast<int>(a) >= static_cast<int>(b) ? a : b; }

Region Region::Ball(int n, double R, const std::vector<Interval>& extra) {
  Region r;
  r.kind = Kind::kBall;
  r.ball_dims = n;
  r.outer = R;
  r.box.resize(n + static_cast<int>(extra.size()));
  for (int i = 0; i < n; ++i) r.box[i] = Interval(-R, R);
  for (size_t j = 0; j < extra.size(); ++j) r.box[n + static_cast<int>(j)] = extra[j];
  return r;
}

Region Region::Annulus(int n, double inner, double outer, const std::vector<Interval>& extra) {
  Region r = Ball(n, outer, extra);
  r.kind = Kind::kAnnulus;
  r.inner = inner;
  return r;
}

Region Region::Box(const IVec& box) {
  Region r;
  r.box = box;
  return r;
}

std::optional<std::string> Region::Validate() const {
  if (box.size() == 0) return "empty search box";
  for (const LevelConstraint& c : constraints) {
    if (!c.h) return "level constraint '" + c.name + "' has no enclosure function";
    if (!(c.lo <= c.hi)) return "level constraint '" + c.name + "' needs lo <= hi";
  }
  for (int i = 0; i < box.size(); ++i)
    if (!IsFinite(box[i])) return "search box coordinate " + std::to_string(i) + " is not finite";
  if (kind == Kind::kBox) return std::nullopt;
  if (ball_dims < 1 || ball_dims > box.size()) return "ball dimension out of range";
  if (!(std::isfinite(outer) && outer >= 0.0)) return "outer radius must be finite and >= 0";
  if (kind == Kind::kAnnulus && !(inner >= 0.0 && inner <= outer))
    return "annulus radii must satisfy 0 <= inner <= outer";
  return std::nullopt;
}

bool LevelConstraint::PossiblyMeets(const IVec& b) const {
  const Interval v = h(b);
  if (IsEmpty(v)) return true;
  return !(v.lower() > hi || v.upper() < lo);
}

bool LevelConstraint::CertainlyContains(const Vec& p) const {
  IVec point(p.size());
  for (int i = 0; i < p.size(); ++i) point[i] = Interval(p[i]);
  const Interval v = h(point);
  if (IsEmpty(v)) return false;
  return lo <= v.lower() && v.upper() <= hi;
}

Region Region::With(LevelConstraint c) const {
  Region r = *this;
  r.constraints.push_back(std::move(c));
  return r;
}

bool Region::PossiblyMeets(const IVec& b) const {
  for (const LevelConstraint& c : constraints)
    if (!c.PossiblyMeets(b)) return false;
  if (kind == Kind::kBox) return true;
  UpwardScope upward;
  const F q = SumSquaresFast(b, ball_dims);
  if (q.lower() > SquareOfFast(outer).upper()) return false;
  if (kind == Kind::kAnnulus && q.upper() < SquareOfFast(inner).lower()) return false;
  return true;
}

bool Region::CertainlyContains(const Vec& p) const {
  for (int i = 0; i < box.size(); ++i)
    if (!(box[i].lower() <= p[i] && p[i] <= box[i].upper())) return false;
  for (const LevelConstraint& c : constraints)
    if (!c.CertainlyContains(p)) return false;
  if (kind == Kind::kBox) return true;
  UpwardScope upward;
  F q(0.0);
  for (int i = 0; i < ball_dims; ++i) q += boost::numeric::square(F(p[i]));
  if (!(q.upper() <= SquareOfFast(outer).lower())) return false;
  if (kind == Kind::kAnnulus && !(q.lower() >= SquareOfFast(inner).upper())) return false;
  return true;
}

BnbResult Maximize(const Objective& f, const Region& region, const BnbOptions& o) {
  if (auto msg = region.Validate()) throw std::invalid_argument("Maximize: " + *msg);
  if (!f.enclose) throw std::invalid_argument("Maximize: objective without an enclosure");
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  BnbResult res;
  double lo = -kInf;
  double finished_hi = -kInf;  // upper bounds of boxes that cannot be bisected further
  std::priority_queue<Node, std::vector<Node>, NodeLess> queue;

  const auto absorb = [&](Evaluated& e) {
    ++res.boxes_processed;
    if (!e.meets) return;
    res.nan_seen = res.nan_seen || e.nan;
    if (e.point && e.point_value.lower() > lo) {
      lo = e.point_value.lower();
      res.witness = e.point;
      res.witness_value = e.point_value;
    }
    if (e.node.upper < lo) return;  // cannot hold the sup: a point of the region beats it
    const int w = WidestCoordinate(e.node.box);
    if (Width(e.node.box[w]) <= o.min_width) {
      finished_hi = std::max(finished_hi, e.node.upper);
      return;
    }
    queue.push(std::move(e.node));
  };

  Evaluated root = EvaluateBox(f, region, region.box, o.mean_value);
  if (!root.meets) {
    res.stop = BnbStop::kEmptyRegion;
    res.enclosure = Interval::empty();
    return res;
  }
  absorb(root);
  const auto current_hi = [&] {
    double hi = finished_hi;
    if (!queue.empty()) hi = std::max(hi, queue.top().upper);
    return hi;
  };

  if (o.progress) {
    o.progress->SetPhase(o.progress_label, static_cast<std::uint64_t>(std::max(0L, o.max_boxes)), "boxes");
    o.progress->SetTimeBudget(o.max_seconds);
  }
  res.stop = BnbStop::kConverged;
  while (true) {
    res.max_queue = std::max<long>(res.max_queue, static_cast<long>(queue.size()));
    const double hi = current_hi();
    if (o.progress) {
      o.progress->SetDone(static_cast<std::uint64_t>(res.boxes_processed));
      if (std::isfinite(hi - lo)) o.progress->SetGap(hi - lo);
    }
    if (o.threshold && (hi < *o.threshold || lo >= *o.threshold)) {
      res.stop = BnbStop::kDecided;
      break;
    }
    if (o.stop_at_point && lo >= *o.stop_at_point) {
      res.stop = BnbStop::kDecided;
      break;
    }
    if (queue.empty()) {
      res.stop = finished_hi > -kInf && !Gap(lo, hi, o) ? BnbStop::kNotBisectable
                                                         : BnbStop::kConverged;
      break;
    }
    if (Gap(lo, hi, o)) {
      res.stop = BnbStop::kConverged;
      break;
    }
    if (res.boxes_processed >= o.max_boxes) {
      res.stop = BnbStop::kBoxBudget;
      break;
    }
    if (elapsed() >= o.max_seconds) {
      res.stop = BnbStop::kTimeBudget;
      break;
    }
    const int batch = std::max(1, std::min<int>(o.batch, static_cast<int>(queue.size())));
    std::vector<IVec> children;
    children.reserve(2 * batch);
    for (int b = 0; b < batch && !queue.empty(); ++b) {
      // Moved out before pop: pop compares only `upper`, which a move leaves intact.
      Node n = std::move(const_cast<Node&>(queue.top()));
      queue.pop();
      if (n.upper < lo) continue;
      const int w = WidestCoordinate(n.box);
      const double m = Mid(n.box[w]);
      IVec left = n.box, right = n.box;
      left[w] = Interval(n.box[w].lower(), m);
      right[w] = Interval(m, n.box[w].upper());
      children.push_back(std::move(left));
      children.push_back(std::move(right));
    }
    std::vector<Evaluated> evaluated(children.size());
    const auto work = [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i)
        evaluated[i] = EvaluateBox(f, region, children[i], o.mean_value);
    };
    if (o.parallel && children.size() > 1) {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, children.size()), work);
    } else {
      work(tbb::blocked_range<size_t>(0, children.size()));
    }
    for (Evaluated& e : evaluated) absorb(e);
  }
  const double hi = current_hi();
  res.enclosure = Interval(std::min(lo, hi), hi, true);
  if (res.nan_seen && !(lo > -kInf)) res.enclosure = Interval(-kInf, kInf, true);
  res.seconds = elapsed();
  return res;
}

BnbResult Minimize(const Objective& f, const Region& region, const BnbOptions& o) {
  Objective neg;
  neg.enclose = [&f](const IVec& b) { return -f.enclose(b); };
  if (f.gradient) neg.gradient = [&f](const IVec& b) -> IVec { return -f.gradient(b); };
  if (f.at_point) neg.at_point = [&f](const Vec& p) { return -f.at_point(p); };
  if (f.hessian) neg.hessian = [&f](const IVec& b) -> IMat { return -f.hessian(b); };
  if (f.gradient_at_point) neg.gradient_at_point = [&f](const Vec& p) -> IVec { return -f.gradient_at_point(p); };
  BnbOptions no = o;
  if (o.threshold) no.threshold = -*o.threshold;
  if (o.stop_at_point) no.stop_at_point = -*o.stop_at_point;
  BnbResult r = Maximize(neg, region, no);
  r.enclosure = -r.enclosure;
  r.witness_value = -r.witness_value;
  return r;
}

}  // namespace fbv::bounds

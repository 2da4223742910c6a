#include "bounds/engine/region.h"

#include <algorithm>
#include <cmath>

namespace fbv::bounds {

namespace {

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

/// r^2. @pre an UpwardScope is alive.
F SquareOfFast(double r) { return boost::numeric::square(F(r)); }

}  // namespace

namespace engine {

Interval SumSquares(const IVec& b, int k) {
  UpwardScope upward;
  return ToInterval(SumSquaresFast(b, k));
}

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

}  // namespace engine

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

}  // namespace fbv::bounds

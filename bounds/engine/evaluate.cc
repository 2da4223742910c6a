#include "bounds/engine/evaluate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fbv::bounds::engine {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using F = FastInterval;

bool AllFinite(const IVec& v, int d) {
  if (v.size() != d) return false;
  for (int i = 0; i < d; ++i)
    if (!IsFinite(v[i])) return false;
  return true;
}

/// Upper end of the Taylor form fc + gc.(X - c) + 1/2 (X - c)^T H (X - c) over X and the region,
/// or +inf when an ingredient is missing or not finite.
double TaylorUpper(const Interval& fc, const IVec& gc, const IMat& H, const Vec& c, const IVec& X,
                   const Region& region) {
  const int d = static_cast<int>(X.size());
  if (!IsFinite(fc) || !AllFinite(gc, d) || H.rows() != d || H.cols() != d) return kInf;
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j)
      if (!IsFinite(H(i, j))) return kInf;
  Vec gm(d);
  for (int i = 0; i < d; ++i) gm[i] = Mid(gc[i]);
  const double lin = LinearSup(gm, c, X, region);
  UpwardScope upward;
  F t = F(fc.upper()) + F(lin);
  for (int i = 0; i < d; ++i) t += (ToFast(gc[i]) - F(gm[i])) * (ToFast(X[i]) - F(c[i]));
  F q(0.0);
  for (int i = 0; i < d; ++i) {
    const F di = ToFast(X[i]) - F(c[i]);
    q += ToFast(H(i, i)) * boost::numeric::square(di);
    for (int j = i + 1; j < d; ++j) {
      const F dj = ToFast(X[j]) - F(c[j]);
      q += (ToFast(H(i, j)) + ToFast(H(j, i))) * (di * dj);
    }
  }
  t += F(0.5) * q;
  return std::isfinite(t.upper()) ? t.upper() : kInf;
}

}  // namespace

EvalPolicy EvalPolicy::From(const BnbOptions& o) {
  EvalPolicy p;
  p.form = o.mean_value ? o.form : BoundingForm::kNatural;
  p.splitter = o.splitter;
  p.contractors = o.contractors.empty() ? nullptr : &o.contractors;
  p.min_width = o.min_width;
  return p;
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

int SplitCoordinate(const IVec& X, const IVec* G, Splitter splitter, double min_width) {
  if (splitter == Splitter::kWidest || G == nullptr || !AllFinite(*G, static_cast<int>(X.size())))
    return -1;
  int best = -1;
  double s = 0.0;
  for (int i = 0; i < X.size(); ++i) {
    const double wi = Width(X[i]);
    if (!(wi > min_width)) continue;
    const double si = boost::numeric::norm((*G)[i]) * wi;
    if (si > s) {
      s = si;
      best = i;
    }
  }
  return best;
}

Evaluated EvaluateBox(const Objective& f, const Region& region, const IVec& X0, const EvalPolicy& policy,
                      double lower_bound) {
  Evaluated e;
  e.node.box = X0;
  if (!region.PossiblyMeets(X0)) {
    e.meets = false;
    return e;
  }
  if (policy.contractors) {
    const ContractContext context{f, region, lower_bound};
    for (const auto& c : *policy.contractors) {
      if (!c->Contract(e.node.box, context) || !region.PossiblyMeets(e.node.box)) {
        e.meets = false;
        return e;
      }
    }
  }
  const IVec& X = e.node.box;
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
  std::optional<IVec> G_memo;       // the gradient enclosure over X, for the splitter
  const bool first_order = policy.form != BoundingForm::kNatural;
  if (first_order && f.gradient) {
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
    G_memo = G;
  }
  if (policy.form == BoundingForm::kSecondOrder && f.hessian && (f.gradient_at_point || f.gradient)) {
    const IMat H = f.hessian(X);
    if (H.rows() == d) {
      const Interval fc = fc_memo ? *fc_memo : at_point(c);
      fc_memo = fc;
      IVec gc;
      if (f.gradient_at_point) {
        gc = f.gradient_at_point(c);
      } else {
        IVec pb(d);
        for (int i = 0; i < d; ++i) pb[i] = Interval(c[i]);
        gc = f.gradient(pb);
      }
      upper = std::min(upper, TaylorUpper(fc, gc, H, c, X, region));
    }
  }
  e.node.upper = std::isnan(upper) ? kInf : upper;
  if (policy.splitter != Splitter::kWidest) {
    if (!G_memo && f.gradient) G_memo = f.gradient(X);
    e.node.split = SplitCoordinate(X, G_memo ? &*G_memo : nullptr, policy.splitter, policy.min_width);
  }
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
  const int k_ball = region.NormDims();
  if (ascent && k_ball < d) {
    Vec y = c;
    for (int i = k_ball; i < d; ++i)
      if ((*ascent)[i] != 0.0) y[i] = (*ascent)[i] > 0.0 ? X[i].upper() : X[i].lower();
    if (k_ball > 0) {
      const double ry = y.head(k_ball).norm();
      if (ry > 0.0 && SumSquares(X, k_ball).upper() >= Square(Interval(region.outer)).lower())
        y.head(k_ball) *= region.outer / ry;
    }
    if (y != c) try_point(y, false);
  }
  if (region.kind != Region::Kind::kBox) {
    const int k = region.ball_dims;
    const double rc = c.head(k).norm();
    const Interval q = SumSquares(X, k);
    if (rc > 0.0 && q.upper() >= Square(Interval(region.outer)).lower() && rc != region.outer) {
      Vec y = c;
      y.head(k) *= region.outer / rc;
      try_point(y, false);
    }
    if (rc > 0.0 && region.kind == Region::Kind::kAnnulus && region.inner > 0.0 &&
        q.lower() <= Square(Interval(region.inner)).upper() && rc != region.inner) {
      Vec y = c;
      y.head(k) *= region.inner / rc;
      try_point(y, false);
    }
  }
  return e;
}

}  // namespace fbv::bounds::engine

#include "bounds/flow/flow_enclosure.h"
#include "bounds/numeric.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fbv::bounds::flow {

Interval Meet(const Interval& a, const Interval& b) {
  if (IsEmpty(a)) return b;
  if (IsEmpty(b)) return a;
  const double lo = std::max(a.lower(), b.lower()), hi = std::min(a.upper(), b.upper());
  if (!(lo <= hi)) return Interval::empty();
  return Interval(lo, hi, true);
}

IVec Meet(const IVec& a, const IVec& b) {
  IVec r(a.size());
  for (int i = 0; i < a.size(); ++i) r[i] = Meet(a[i], b[i]);
  return r;
}

IVec HullOf(const IVec& a, const IVec& b) {
  IVec r(a.size());
  for (int i = 0; i < a.size(); ++i) r[i] = Hull(a[i], b[i]);
  return r;
}

IVec BallBox(int n, const Interval& r) {
  const double m = std::max(std::abs(r.lower()), std::abs(r.upper()));
  return IVec::Constant(n, IsEmpty(r) ? Interval::empty() : Interval(-m, m, true));
}

Vec MidPoint(const IVec& x) {
  Vec c(x.size());
  for (int i = 0; i < x.size(); ++i) c[i] = Mid(x[i]);
  return c;
}

double MaxWidth(const IVec& x) {
  double w = 0.0;
  for (int i = 0; i < x.size(); ++i) {
    if (IsEmpty(x[i])) return std::numeric_limits<double>::quiet_NaN();
    w = std::max(w, Width(x[i]));
  }
  return w;
}

bool StrictlyInside(const IVec& inner, const IVec& outer) {
  for (int i = 0; i < inner.size(); ++i) {
    if (!IsFinite(inner[i]) || !IsFinite(outer[i])) return false;
    if (!(inner[i].lower() > outer[i].lower() && inner[i].upper() < outer[i].upper())) return false;
  }
  return true;
}

IVec MatVec(const IMat& J, const IVec& v) {
  IVec r(J.rows());
  for (int i = 0; i < J.rows(); ++i) {
    Interval acc(0.0);
    for (int j = 0; j < J.cols(); ++j) acc += J(i, j) * v[j];
    r[i] = acc;
  }
  return r;
}

namespace {

bool AllFinite(const IVec& x) {
  for (int i = 0; i < x.size(); ++i)
    if (!IsFinite(x[i])) return false;
  return true;
}


/// f over X in mean-value form around the centre, intersected with the natural form.
IVec MeanValueF(const Problem& p, const IVec& X, const IVec& u) {
  const IVec natural = p.F(X, u);
  const IVec c = PointBox(MidPoint(X));
  const IVec centred = p.F(c, u) + MatVec(p.JacobianFx(X, u), X - c);
  return Meet(natural, centred);
}

/// Infinity-norm bound of an interval matrix (upper end of max_i sum_j |J_ij|).
Interval InfNormUpper(const IMat& J) {
  Interval best(0.0);
  for (int i = 0; i < J.rows(); ++i) {
    Interval row(0.0);
    for (int j = 0; j < J.cols(); ++j) {
      if (!IsFinite(J(i, j))) return Interval::empty();
      row += Interval(boost::numeric::norm(J(i, j)));
    }
    best = Interval(std::max(best.upper(), row.upper()));
  }
  return best;
}

struct Piece {
  IVec P, D, E;  // a-priori box, displacement, excursion (relative to the piece's start)
};

std::optional<Piece> EnclosePiece(const Problem& p, const IVec& Xi, const IVec& u, const Interval& h,
                                  const Interval& qbar, const IVec& Bq, int max_inflations) {
  const auto P = APrioriBox(p, Xi, u, h, qbar, max_inflations);
  if (!P) return std::nullopt;
  const IVec fP = p.F(*P, u);
  const IVec v = fP + Bq;
  const IMat JP = p.JacobianFx(*P, u);
  const Interval h2 = Square(h) / Interval(2.0);
  IVec D = h * MeanValueF(p, Xi, u) + h2 * MatVec(JP, v) + h * Bq;
  // First-order form, valid too: x(h) - x(0) in h (f(P, u) + B_qbar).
  D = Meet(D, h * v);
  Piece piece;
  piece.P = *P;
  piece.D = D;
  piece.E = Interval(0.0, h.upper()) * v;
  if (!AllFinite(piece.D) || !AllFinite(piece.E)) return std::nullopt;
  return piece;
}

FlowEnclosure ClosedForm(const Problem& p, const ClosedFormFlow& cf, const IVec& X, const IVec& u,
                         const Interval& delta, const Interval& qbar, const IVec& Pall) {
  const int n = static_cast<int>(X.size());
  FlowEnclosure r;
  const IVec c = PointBox(MidPoint(X));
  const IMat I = IMat::Identity(n, n);
  auto displacement = [&](const Interval& t) {
    const IVec natural = cf.EncloseNominalFlow(X, u, t) - X;
    const IVec centred = (cf.EncloseNominalFlow(c, u, t) - c) +
                         MatVec(cf.EncloseNominalFlowJacobian(X, u, t) - I, X - c);
    return Meet(natural, centred);
  };
  // Gronwall radius for the disturbance: |x(t) - Phi_t(x)|_inf <= qbar (e^{K t} - 1) / K.
  const Interval K = InfNormUpper(p.JacobianFx(Pall, u));
  const Interval tq = Interval(delta.upper());
  Interval radius;
  if (IsEmpty(K)) return r;
  if (K.upper() > 1e-300)
    radius = qbar * (exp(K * tq) - Interval(1.0)) / K;
  else
    radius = qbar * tq;
  radius = Interval(radius.upper());
  const IVec Bq = BallBox(n, radius);
  r.displacement = displacement(delta) + Bq;
  r.excursion = displacement(Interval(0.0, delta.upper())) + Bq;
  r.apriori = Pall;
  r.endpoint = Meet(X + r.displacement, Pall);
  r.ok = AllFinite(r.displacement) && AllFinite(r.excursion);
  r.closed_form = true;
  return r;
}

}  // namespace

std::optional<IVec> APrioriBox(const Problem& p, const IVec& X, const IVec& u, const Interval& h,
                               const Interval& qbar, int max_inflations) {
  const int n = static_cast<int>(X.size());
  const IVec Bq = BallBox(n, qbar);
  const Interval span(0.0, h.upper());
  IVec P = X + span * (p.F(X, u) + Bq);
  if (!AllFinite(P)) return std::nullopt;
  for (int k = 0; k < max_inflations; ++k) {
    // Inflate: 10% of the width plus a small absolute amount, so that the test can be strict.
    IVec Pin(n);
    for (int i = 0; i < n; ++i) {
      const double w = Width(P[i]);
      const double eps = 0.1 * w + 1e-12 * (1.0 + std::abs(Mid(P[i]))) + 1e-15;
      Pin[i] = P[i] + Interval(-eps, eps);
    }
    const IVec Q = X + span * (p.F(Pin, u) + Bq);
    if (!AllFinite(Q)) return std::nullopt;
    if (StrictlyInside(Q, Pin)) return Pin;
    P = HullOf(Q, Pin);
  }
  return std::nullopt;
}

FlowEnclosure EncloseFlow(const Problem& p, const IVec& X, const IVec& u, const Interval& delta,
                          const Interval& qbar, const FlowOptions& options) {
  const int n = static_cast<int>(X.size());
  const IVec Bq = BallBox(n, qbar);
  int k0 = std::max(1, options.substeps);
  if (options.h_lipschitz > 0.0) {
    const Interval K = InfNormUpper(p.JacobianFx(X, u));
    if (IsFinite(K)) {
      const double want = std::ceil(delta.upper() * K.upper() / options.h_lipschitz);
      if (want > k0) k0 = static_cast<int>(std::min<double>(want, std::max(1, options.max_substeps)));
    }
  }
  for (int k = k0; k <= std::max(k0, options.max_substeps); k *= 2) {
    const Interval h = delta / Interval(static_cast<double>(k));
    IVec D = IVec::Constant(n, Interval(0.0));
    IVec E = IVec::Constant(n, Interval(0.0));
    IVec Pall = X;
    std::vector<IVec> pieceP, pieceE;
    bool ok = true;
    for (int i = 0; i < k && ok; ++i) {
      const IVec Xi = X + D;
      const auto piece = EnclosePiece(p, Xi, u, h, qbar, Bq, options.max_inflations);
      if (!piece) {
        ok = false;
        break;
      }
      pieceP.push_back(piece->P);
      pieceE.push_back(D + piece->E);
      E = HullOf(E, D + piece->E);
      D = D + piece->D;
      Pall = HullOf(Pall, piece->P);
    }
    if (!ok) continue;
    if (options.use_closed_form)
      if (const auto* cf = FindCapability<ClosedFormFlow>(p)) {
        FlowEnclosure r = ClosedForm(p, *cf, X, u, delta, qbar, Pall);
        if (r.ok) {
          // Both are enclosures of the same sets: keep the tighter of each component.
          r.displacement = Meet(r.displacement, D);
          r.excursion = Meet(r.excursion, E);
          r.endpoint = Meet(r.endpoint, X + D);
          r.substeps = k;
          r.piece_apriori = pieceP;
          r.piece_excursion = pieceE;
          return r;
        }
      }
    FlowEnclosure r;
    r.ok = true;
    r.apriori = Pall;
    r.displacement = D;
    r.excursion = E;
    r.endpoint = Meet(X + D, Pall);
    r.substeps = k;
    r.piece_apriori = std::move(pieceP);
    r.piece_excursion = std::move(pieceE);
    return r;
  }
  return FlowEnclosure{};
}

}  // namespace fbv::bounds::flow

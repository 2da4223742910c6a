#include "bounds/decay.h"

#include <cmath>
#include <algorithm>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace fbv::bounds {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The candidate inputs of the general (non-control-affine) case.
std::vector<Vec> CandidateInputs(const std::vector<Interval>& ubox) {
  const int m = static_cast<int>(ubox.size());
  std::vector<Vec> out;
  if (m == 0) {
    out.emplace_back(0);
    return out;
  }
  const int per = m <= 4 ? 5 : 2;
  long long total = 1;
  for (int j = 0; j < m; ++j) total *= per;
  if (total > 100000) total = 0;
  for (long long idx = 0; idx < total; ++idx) {
    Vec u(m);
    long long r = idx;
    for (int j = 0; j < m; ++j) {
      const int k = static_cast<int>(r % per);
      r /= per;
      u[j] = ubox[j].lower() + (ubox[j].upper() - ubox[j].lower()) * k / (per - 1);
    }
    out.push_back(u);
  }
  Vec c(m);
  for (int j = 0; j < m; ++j) c[j] = Mid(ubox[j]);
  out.push_back(c);
  return out;
}
}  // namespace

double LowerDini(const ClfPoint& clf, const Vec& theta) {
  double best = kNaN;
  for (const Vec& g : clf.active_gradients) {
    const double d = g.dot(theta);
    if (std::isnan(best) || d < best) best = d;
  }
  return best;
}

DecayPoint DecayAt(const Problem& p, const Vec& x) {
  if (x.size() != p.n())
    throw std::invalid_argument("DecayAt: problem '" + p.name() + "' has state dimension " +
                                std::to_string(p.n()) + ", got " + std::to_string(x.size()));
  DecayPoint out;
  out.clf = p.EvalL(x);
  const int m = p.m();
  out.u = Vec::Zero(m);
  if (out.clf.active_gradients.empty()) {
    out.w = out.dini = kNaN;
    return out;
  }
  double best = std::numeric_limits<double>::infinity();
  out.exact = true;
  for (std::size_t i = 0; i < out.clf.active_gradients.size(); ++i) {
    const InputMinimum mi = MinimizeOverInputs(p, x, out.clf.active_gradients[i]);
    out.exact = mi.exact;
    if (mi.value < best) {
      best = mi.value;
      out.u = mi.u;
      out.active_index = static_cast<int>(i);
    }
  }
  out.dini = best;
  out.w = -best;
  return out;
}

Interval EncloseDiniWithInput(const Problem& p, const IVec& box, const Vec& u) {
  IVec ub(u.size());
  for (int j = 0; j < u.size(); ++j) ub[j] = Interval(u[j]);
  return p.EncloseDini(box, ub);
}

Vec VertexInput(const std::vector<Interval>& U, const Vec& c) {
  Vec u(static_cast<int>(U.size()));
  for (int j = 0; j < u.size(); ++j) {
    if (c[j] > 0.0) u[j] = U[j].lower();
    else if (c[j] < 0.0) u[j] = U[j].upper();
    else u[j] = Mid(U[j]);
  }
  return u;
}

Vec MignitudeInput(const std::vector<Interval>& U, const IVec& c) {
  Vec u(static_cast<int>(U.size()));
  for (int j = 0; j < u.size(); ++j) {
    if (!IsEmpty(c[j]) && c[j].lower() > 0.0) u[j] = U[j].lower();
    else if (!IsEmpty(c[j]) && c[j].upper() < 0.0) u[j] = U[j].upper();
    else u[j] = Mid(U[j]);
  }
  return u;
}

InputMinimum MinimizeOverInputs(const Problem& p, const Vec& x, const Vec& g) {
  if (x.size() != p.n() || g.size() != p.n())
    throw std::invalid_argument("MinimizeOverInputs: problem '" + p.name() + "' has state dimension " +
                                std::to_string(p.n()) + ", got x of size " + std::to_string(x.size()) +
                                " and g of size " + std::to_string(g.size()));
  const std::vector<Interval>& U = p.input_box();
  InputMinimum out;
  if (p.control_affine()) {
    out.exact = true;
    out.u = VertexInput(U, p.InputMatrix(x).transpose() * g);
    out.value = g.dot(p.F(x, out.u));
    return out;
  }
  out.value = std::numeric_limits<double>::infinity();
  out.u = Vec::Zero(p.m());
  for (const Vec& u : CandidateInputs(U)) {
    const double d = g.dot(p.F(x, u));
    if (d < out.value) {
      out.value = d;
      out.u = u;
    }
  }
  return out;
}

namespace {

IVec PointBoxOf(const Vec& x) {
  IVec b(x.size());
  for (int i = 0; i < x.size(); ++i) b[i] = Interval(x[i]);
  return b;
}

Interval Dot(const IVec& a, const IVec& b) {
  Interval d(0.0);
  for (int i = 0; i < a.size(); ++i) d += a[i] * b[i];
  return d;
}

/// The signs of c_j = (B(x)^T g)_j seen at the centre and the face centres of the box, over every
/// active gradient there, as an interval per input: [-1, 1] when both signs (or 0) were seen. A
/// candidate choice for MignitudeInput when the model gives no interval B(X).
IVec SampledInputSigns(const Problem& p, const IVec& box) {
  const int n = p.n(), m = p.m();
  std::vector<bool> pos(m, false), neg(m, false), zero(m, false);
  Vec c(n);
  for (int i = 0; i < n; ++i) c[i] = Mid(box[i]);
  const auto look = [&](const Vec& x) {
    const ClfPoint q = p.EvalL(x);
    if (q.active_gradients.empty()) {
      std::fill(zero.begin(), zero.end(), true);
      return;
    }
    const Mat B = p.InputMatrix(x);
    for (const Vec& g : q.active_gradients) {
      const Vec cj = B.transpose() * g;
      for (int j = 0; j < m; ++j) {
        if (cj[j] > 0.0) pos[j] = true;
        else if (cj[j] < 0.0) neg[j] = true;
        else zero[j] = true;
      }
    }
  };
  look(c);
  for (int i = 0; i < n; ++i) {
    for (const double e : {box[i].lower(), box[i].upper()}) {
      if (!std::isfinite(e)) continue;
      Vec x = c;
      x[i] = e;
      look(x);
    }
  }
  IVec s(m);
  for (int j = 0; j < m; ++j)
    s[j] = zero[j] || (pos[j] && neg[j]) ? Interval(-1.0, 1.0) : Interval(pos[j] ? 1.0 : -1.0);
  return s;
}

}  // namespace

Interval EncloseDecayRateOnBox(const Problem& p, const IVec& box) {
  const int n = p.n(), m = p.m();
  const std::vector<Interval>& U = p.input_box();
  IVec Ubox(m);
  for (int j = 0; j < m; ++j) Ubox[j] = U[j];
  const Interval all = p.EncloseDini(box, Ubox);
  if (IsEmpty(all)) return Interval::empty();
  const double w_upper = -all.lower();
  if (std::isnan(w_upper)) return Interval::empty();
  double w_lower = p.DecayRateLowerBound(box);
  if (std::isnan(w_lower)) w_lower = -std::numeric_limits<double>::infinity();

  std::vector<Vec> tried;
  const auto try_input = [&](const Vec& u) {
    for (const Vec& v : tried)
      if (v == u) return;
    tried.push_back(u);
    const Interval d = p.EncloseDini(box, PointBoxOf(u));
    if (!IsEmpty(d) && !std::isnan(d.upper())) w_lower = std::max(w_lower, -d.upper());
  };

  Vec c(n);
  for (int i = 0; i < n; ++i) c[i] = Mid(box[i]);
  const ClfPoint at_centre = p.EvalL(c);
  if (p.control_affine()) {
    std::optional<IMat> B = p.JacobianFu(box, Ubox);
    bool have_B = B && B->rows() == n && B->cols() == m;
    for (int i = 0; have_B && i < n; ++i)
      for (int j = 0; have_B && j < m; ++j) have_B = IsFinite((*B)(i, j));
    if (have_B) {
      const std::vector<IVec> pieces = p.EncloseGradients(box);
      // The input common to all pieces: a vertex where every piece's c_j has one sign.
      IVec common(m);
      for (int j = 0; j < m; ++j) common[j] = Interval::empty();
      bool first = true;
      for (const IVec& G : pieces) {
        if (G.size() != n) continue;
        IVec cG(m);
        for (int j = 0; j < m; ++j) {
          Interval s(0.0);
          for (int i = 0; i < n; ++i) s += (*B)(i, j) * G[i];
          cG[j] = s;
        }
        for (int j = 0; j < m; ++j) common[j] = first ? cG[j] : Hull(common[j], cG[j]);
        first = false;
        if (pieces.size() == 1) {
          // (a) the mignitude bound on the box U' = [u0 - r, u0 + r] inside U (w_U >= w_U').
          Vec u0(m);
          for (int j = 0; j < m; ++j) u0[j] = Mid(U[j]);
          const Interval A = Dot(G, p.F(box, PointBoxOf(u0)));
          Interval b = -Interval(A.upper());
          for (int j = 0; j < m; ++j) {
            const double r = std::min((Interval(u0[j]) - Interval(U[j].lower())).lower(),
                                      (Interval(U[j].upper()) - Interval(u0[j])).lower());
            const double mig = IsEmpty(cG[j]) ? 0.0 : abs(cG[j]).lower();
            if (r > 0.0 && mig > 0.0) b += Interval(r) * Interval(mig);
          }
          if (!IsEmpty(b) && !std::isnan(b.lower())) w_lower = std::max(w_lower, b.lower());
        }
      }
      if (!first) try_input(MignitudeInput(U, common));
    } else {
      try_input(MignitudeInput(U, SampledInputSigns(p, box)));
    }
    if (!at_centre.active_gradients.empty()) {
      const Mat Bc = p.InputMatrix(c);
      for (const Vec& g : at_centre.active_gradients) try_input(VertexInput(U, Bc.transpose() * g));
    }
  } else {
    for (const Vec& g : at_centre.active_gradients) try_input(MinimizeOverInputs(p, c, g).u);
  }
  return Interval(std::min(w_lower, w_upper), w_upper, true);
}

}  // namespace fbv::bounds

#include "bounds/decay.h"

#include <cmath>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "bounds/numeric.h"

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



/// An enclosure of B(x) over the box for a control-affine f = f0 + B u: Problem::JacobianFu when
/// the model gives it (*from_model = true), else the difference quotients
/// (f(X, u1) - f(X, u0)) / (u1_j - u0_j), u1 = u0 with u1_j = hi_j, exact in exact arithmetic because f is affine in u (tight at
/// point boxes, wide on wide boxes). nullopt when neither is finite.
std::optional<IMat> InputMatrixOver(const Problem& p, const IVec& box, bool* from_model) {
  const int n = p.n(), m = p.m();
  IVec Ubox(m);
  for (int j = 0; j < m; ++j) Ubox[j] = p.input_box()[j];
  const auto finite = [&](const IMat& B) {
    if (B.rows() != n || B.cols() != m) return false;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j)
        if (!IsFinite(B(i, j))) return false;
    return true;
  };
  if (std::optional<IMat> B = p.JacobianFu(box, Ubox); B && finite(*B)) {
    *from_model = true;
    return B;
  }
  *from_model = false;
  IVec u0(m);
  for (int j = 0; j < m; ++j) u0[j] = Interval(Mid(p.input_box()[j]));
  const IVec f0 = p.F(box, u0);
  IMat B(n, m);
  for (int j = 0; j < m; ++j) {
    IVec u1 = u0;
    u1[j] = Interval(p.input_box()[j].upper());
    const Interval hj = u1[j] - u0[j];
    if (!(hj.lower() > 0.0)) return std::nullopt;
    const IVec f1 = p.F(box, u1);
    for (int i = 0; i < n; ++i) B(i, j) = (f1[i] - f0[i]) / hj;
  }
  if (!finite(B)) return std::nullopt;
  return B;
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
  double w_upper = -all.lower();
  if (std::isnan(w_upper)) return Interval::empty();
  double w_lower = p.DecayRateLowerBound(box);
  if (std::isnan(w_lower)) w_lower = -std::numeric_limits<double>::infinity();

  std::vector<Vec> tried;
  const auto try_input = [&](const Vec& u) {
    for (const Vec& v : tried)
      if (v == u) return;
    tried.push_back(u);
    const Interval d = p.EncloseDini(box, PointBox(u));
    if (!IsEmpty(d) && !std::isnan(d.upper())) w_lower = std::max(w_lower, -d.upper());
  };

  Vec c(n);
  for (int i = 0; i < n; ++i) c[i] = Mid(box[i]);
  const ClfPoint at_centre = p.EvalL(c);
  if (p.control_affine()) {
    bool from_model = false;
    const std::optional<IMat> B = InputMatrixOver(p, box, &from_model);
    const std::vector<IVec> pieces = B ? p.EncloseGradients(box) : std::vector<IVec>{};
    Vec u0(m);
    std::vector<double> r_in(m), r_out(m);  // U' = u0 + [-r_in, r_in] inside U, u0 + [-r_out, r_out] around it
    for (int j = 0; j < m; ++j) {
      u0[j] = Mid(U[j]);
      const Interval below = Interval(u0[j]) - Interval(U[j].lower());
      const Interval above = Interval(U[j].upper()) - Interval(u0[j]);
      r_in[j] = std::max(0.0, std::min(below.lower(), above.lower()));
      r_out[j] = std::max(below.upper(), above.upper());
    }
    const IVec f_u0 = pieces.empty() ? IVec() : p.F(box, PointBox(u0));
    IVec common(m);
    for (int j = 0; j < m; ++j) common[j] = Interval::empty();
    bool first = true, upper_ok = !pieces.empty();
    double upper_from_pieces = -std::numeric_limits<double>::infinity();
    for (const IVec& G : pieces) {
      if (G.size() != n) {
        upper_ok = false;
        continue;
      }
      IVec cG(m);
      for (int j = 0; j < m; ++j) {
        Interval sum(0.0);
        for (int i = 0; i < n; ++i) sum += (*B)(i, j) * G[i];
        cG[j] = sum;
      }
      for (int j = 0; j < m; ++j) common[j] = first ? cG[j] : Hull(common[j], cG[j]);
      first = false;
      const Interval A = Dot(G, f_u0);
      // Upper end: min over U of <g, f> >= <g, f(x, u0)> - sum_j r_out_j |c_j| for every piece, and
      // D_theta L(x) lies in the hull over the pieces (Problem::EncloseGradients).
      Interval up = -Interval(A.lower());
      for (int j = 0; j < m; ++j) up += Interval(r_out[j]) * Interval(IsEmpty(cG[j]) ? NAN : norm(cG[j]));
      if (IsEmpty(up) || std::isnan(up.upper())) upper_ok = false;
      else upper_from_pieces = std::max(upper_from_pieces, up.upper());
      if (pieces.size() == 1) {
        // (a) the mignitude bound on U' inside U (a minimum over a subset is larger: w_U >= w_U').
        Interval b = -Interval(A.upper());
        for (int j = 0; j < m; ++j) {
          const double mig = IsEmpty(cG[j]) ? 0.0 : abs(cG[j]).lower();
          if (r_in[j] > 0.0 && mig > 0.0) b += Interval(r_in[j]) * Interval(mig);
        }
        if (!IsEmpty(b) && !std::isnan(b.lower())) w_lower = std::max(w_lower, b.lower());
      }
    }
    if (upper_ok) w_upper = std::min(w_upper, upper_from_pieces);
    if (!first) try_input(MignitudeInput(U, common));
    if (!from_model) try_input(MignitudeInput(U, SampledInputSigns(p, box)));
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

namespace fbv::bounds {

namespace {

/// The product of two interval matrices (outward rounded, entry by entry).
IMat Product(const IMat& a, const IMat& b) {
  IMat c = IMat::Constant(a.rows(), b.cols(), Interval(0.0));
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < b.cols(); ++j)
      for (int k = 0; k < a.cols(); ++k) c(i, j) += a(i, k) * b(k, j);
  return c;
}

bool IsPoint(const Interval& x) { return IsFinite(x) && x.lower() == x.upper(); }
bool IsZero(const Interval& x) { return x.lower() == 0.0 && x.upper() == 0.0; }

/// True when an interval Cholesky factorisation of the symmetric interval matrix S succeeds (every
/// pivot certainly positive): then every symmetric matrix with entries in S is positive definite.
bool IntervalCholeskySucceeds(const IMat& S) {
  const int n = static_cast<int>(S.rows());
  IMat L = IMat::Constant(n, n, Interval(0.0));
  for (int k = 0; k < n; ++k) {
    Interval d = S(k, k);
    for (int j = 0; j < k; ++j) d -= Square(L(k, j));
    if (IsEmpty(d) || !(d.lower() > 0.0)) return false;
    L(k, k) = sqrt(d);
    for (int i = k + 1; i < n; ++i) {
      Interval v = Hull(S(i, k), S(k, i));
      for (int j = 0; j < k; ++j) v -= L(i, j) * L(k, j);
      L(i, k) = v / L(k, k);
      if (IsEmpty(L(i, k)) || !IsFinite(L(i, k))) return false;
    }
  }
  return true;
}

}  // namespace

std::optional<LinearQuadratic> DetectLinearQuadratic(const Problem& p, double R) {
  if (!p.control_affine() || !(R > 0.0) || !std::isfinite(R)) return std::nullopt;
  const int n = p.n(), m = p.m();
  LinearQuadratic s;
  IVec U(m), u0 = IVec::Constant(m, Interval(0.0));
  for (int j = 0; j < m; ++j) {
    const Interval& Uj = p.input_box()[j];
    if (!(Uj.upper() > 0.0) || Uj.lower() != -Uj.upper() || !IsFinite(Uj)) return std::nullopt;
    s.r.push_back(Uj.upper());
    U[j] = Uj;
  }
  const IVec ball = IVec::Constant(n, Interval(-R, R));
  const IVec zero = IVec::Constant(n, Interval(0.0));
  s.A = p.JacobianFx(ball, U);
  if (s.A.rows() != n || s.A.cols() != n) return std::nullopt;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      if (!IsPoint(s.A(i, k))) return std::nullopt;
  const IVec f00 = p.F(zero, u0);
  for (int i = 0; i < n; ++i)
    if (!IsZero(f00[i])) return std::nullopt;
  s.B = IMat(n, m);
  for (int j = 0; j < m; ++j) {
    IVec ue = u0;
    ue[j] = Interval(s.r[j]);
    const IVec f = p.F(zero, ue);
    for (int i = 0; i < n; ++i) {
      s.B(i, j) = f[i] / Interval(s.r[j]);
      if (!IsFinite(s.B(i, j))) return std::nullopt;
    }
  }
  const std::optional<IMat> H = p.EncloseHessian(ball);
  if (!H || H->rows() != n || H->cols() != n) return std::nullopt;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      if (!IsPoint((*H)(i, k)) || (*H)(i, k).lower() != (*H)(k, i).lower()) return std::nullopt;
  s.H = *H;
  if (!IsZero(p.EncloseL(zero))) return std::nullopt;
  const std::vector<IVec> g0 = p.EncloseGradients(zero);
  if (g0.empty()) return std::nullopt;
  for (const IVec& g : g0) {
    if (g.size() != n) return std::nullopt;
    for (int i = 0; i < n; ++i)
      if (!IsZero(g[i])) return std::nullopt;
  }
  return s;
}

double LeastEigenvalueLowerBound(const IMat& N) {
  const int n = static_cast<int>(N.rows());
  if (n == 0 || N.cols() != n) return -std::numeric_limits<double>::infinity();
  Mat mid(n, n);
  double rad = 0.0, scale = 0.0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      if (!IsFinite(N(i, k))) return -std::numeric_limits<double>::infinity();
      mid(i, k) = Mid(N(i, k));
      rad = std::max(rad, Width(N(i, k)) / 2.0);
      scale = std::max(scale, std::abs(mid(i, k)));
    }
  mid = 0.5 * (mid + mid.transpose());
  Eigen::SelfAdjointEigenSolver<Mat> es(mid, Eigen::EigenvaluesOnly);
  const double l0 = es.eigenvalues().minCoeff();
  double margin = 1e-13 * (scale + std::abs(l0)) + n * rad + std::numeric_limits<double>::min();
  for (int attempt = 0; attempt < 12; ++attempt, margin *= 8.0) {
    const double sigma = l0 - margin;
    IMat S = N;
    for (int i = 0; i < n; ++i) S(i, i) -= Interval(sigma);
    if (IntervalCholeskySucceeds(S)) return sigma;
  }
  return -std::numeric_limits<double>::infinity();
}

double LinearQuadraticSphereBound(const LinearQuadratic& s, double t, Vec* candidate) {
  const int n = static_cast<int>(s.A.rows()), m = static_cast<int>(s.B.cols());
  const IMat HA = Product(s.H, s.A);
  IMat M(n, n);
  double scale = 0.0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      M(i, k) = -(HA(i, k) + HA(k, i)) / Interval(2.0);
      scale = std::max(scale, norm(M(i, k)));
    }
  const IMat beta = Product(s.H, s.B);  // column j: beta_j = H B e_j, (B^T grad L(x))_j = beta_j^T x
  std::vector<double> kappa_max(m, 0.0), beta_sq(m, 0.0);
  for (int j = 0; j < m; ++j) {
    Interval q(0.0);
    for (int i = 0; i < n; ++i) q += Square(beta(i, j));
    const double norm_up = sqrt(q).upper();
    beta_sq[j] = q.upper();
    if (!(norm_up > 0.0) || !std::isfinite(norm_up)) continue;
    kappa_max[j] = std::max(0.0, (Interval(s.r[j]) / (Interval(t) * Interval(norm_up))).lower());
  }
  // Any kappa_j in [0, r_j / (t |beta_j|)] gives a valid bound; a huge kappa makes N so badly
  // conditioned that the verified factorisation needs a wide margin, so several caps are tried.
  double lambda = -std::numeric_limits<double>::infinity();
  IMat N = M;
  for (const double cap : {1e2, 1e4, 1e6, 1e8, std::numeric_limits<double>::infinity()}) {
    IMat Nc = M;
    for (int j = 0; j < m; ++j) {
      double kappa = kappa_max[j];
      if (beta_sq[j] > 0.0) kappa = std::min(kappa, cap * std::max(scale, 1e-300) / beta_sq[j]);
      if (!(kappa > 0.0)) continue;
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) Nc(i, k) += Interval(kappa) * beta(i, j) * beta(k, j);
    }
    const double l = LeastEigenvalueLowerBound(Nc);
    if (l > lambda || !std::isfinite(lambda)) {
      if (std::isfinite(l)) lambda = l;
      N = Nc;
    }
  }
  if (candidate) {
    Mat mid(n, n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) mid(i, k) = Mid(N(i, k));
    Eigen::SelfAdjointEigenSolver<Mat> es(0.5 * (mid + mid.transpose()));
    Vec v = es.eigenvectors().col(0);
    // Project onto the switching set {beta_j^T x = 0} where that keeps most of v: the |.| terms,
    // first order in the distance, vanish there (the quadratic penalty of N sees them to second
    // order only).
    Mat bm(n, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) bm(i, j) = Mid(beta(i, j));
    if (m < n) {
      const Vec pv = v - bm * (bm.transpose() * bm).ldlt().solve(bm.transpose() * v);
      if (pv.allFinite() && pv.norm() > 0.5 * v.norm()) v = pv;
    }
    *candidate = v * (t / v.norm());
  }
  if (!std::isfinite(lambda)) return -std::numeric_limits<double>::infinity();
  return (Square(Interval(t)) * Interval(lambda)).lower();
}

BnbResult MinimizeDecayRate(const Problem& p, double inner, double outer, const BnbOptions& options) {
  const int n = p.n();
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  Objective f;
  f.enclose = [&p](const IVec& b) { return EncloseDecayRateOnBox(p, b); };
  const Region annulus = Region::Annulus(n, inner, outer);
  const std::optional<LinearQuadratic> lq =
      inner > 0.0 && outer >= inner ? DetectLinearQuadratic(p, outer) : std::nullopt;
  if (!lq) return Minimize(f, annulus, options);

  constexpr double kInf = std::numeric_limits<double>::infinity();
  BnbResult out;
  double lo = kInf, hi = kInf;
  for (const double t : {inner, outer}) {
    Vec cand;
    lo = std::min(lo, LinearQuadraticSphereBound(*lq, t, &cand));
    for (const double scale : {1.0, 1.0 + 1e-12, 1.0 - 1e-12, 1.0 + 1e-9, 1.0 - 1e-9}) {
      const Vec x = cand * scale;
      if (!annulus.CertainlyContains(x)) continue;
      IVec xb(n);
      for (int i = 0; i < n; ++i) xb[i] = Interval(x[i]);
      const Interval w = EncloseDecayRateOnBox(p, xb);
      if (!IsEmpty(w) && w.upper() < hi) {
        hi = w.upper();
        out.witness = x;
        out.witness_value = w;
      }
      break;
    }
  }
  const auto done = [&](double l, double h) {
    if (options.threshold && (l > *options.threshold || h <= *options.threshold)) return BnbStop::kDecided;
    if (options.stop_at_point && h <= *options.stop_at_point) return BnbStop::kDecided;
    if (h - l <= std::max(options.abs_tol, options.rel_tol * std::max(std::abs(l), std::abs(h))))
      return BnbStop::kConverged;
    return BnbStop::kBoxBudget;  // not done
  };
  BnbStop stop = done(lo, hi);
  if (stop == BnbStop::kBoxBudget) {
    // The radial reduction: branch and bound on the two boundary shells only.
    const double in_hi = std::min(outer, inner * (1.0 + 1e-9));
    const double out_lo = std::max(inner, outer * (1.0 - 1e-9));
    BnbOptions o = options;
    o.max_seconds = options.max_seconds / 2.0;
    o.max_boxes = std::max(1L, options.max_boxes / 2);
    const BnbResult r1 = Minimize(f, Region::Annulus(n, inner, in_hi), o);
    o.max_seconds = std::max(1e-3, options.max_seconds - elapsed());
    o.max_boxes = std::max(1L, options.max_boxes - r1.boxes_processed);
    const BnbResult r2 = Minimize(f, Region::Annulus(n, out_lo, outer), o);
    out.boxes_processed = r1.boxes_processed + r2.boxes_processed;
    out.max_queue = std::max(r1.max_queue, r2.max_queue);
    out.nan_seen = r1.nan_seen || r2.nan_seen;
    lo = std::max(lo, std::min(r1.enclosure.lower(), r2.enclosure.lower()));
    for (const BnbResult* r : {&r1, &r2})
      if (r->witness && r->enclosure.upper() < hi) {
        hi = r->enclosure.upper();
        out.witness = r->witness;
        out.witness_value = r->witness_value;
      }
    stop = done(lo, hi);
    if (stop == BnbStop::kBoxBudget) {
      const auto rank = [](BnbStop s) {
        return s == BnbStop::kTimeBudget ? 3 : s == BnbStop::kBoxBudget ? 2 : s == BnbStop::kNotBisectable ? 1 : 0;
      };
      stop = rank(r1.stop) >= rank(r2.stop) ? r1.stop : r2.stop;
      if (rank(stop) == 0) stop = BnbStop::kNotBisectable;
    }
  }
  out.enclosure = Interval(std::min(lo, hi), hi, true);
  out.stop = stop;
  out.seconds = elapsed();
  return out;
}

}  // namespace fbv::bounds

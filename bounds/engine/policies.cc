#include <cmath>
#include <limits>
#include <vector>

#include "bounds/engine/policies.h"

namespace fbv::bounds {

std::string ToString(BoundingForm form) {
  switch (form) {
    case BoundingForm::kNatural: return "natural";
    case BoundingForm::kCentred: return "centred";
    case BoundingForm::kSecondOrder: return "second-order";
  }
  return "unknown";
}

std::string ToString(Splitter splitter) {
  switch (splitter) {
    case Splitter::kWidest: return "widest";
    case Splitter::kSmear: return "smear";
  }
  return "unknown";
}

namespace {

using F = FastInterval;

/// Lower and upper ends of sum_{j < k, j != i} X_j^2 for every i, outward rounded.
/// @pre an UpwardScope is alive.
void SumsWithout(const IVec& X, int k, std::vector<F>& out) {
  out.assign(k, F(0.0));
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      if (j != i) out[i] += boost::numeric::square(ToFast(X[j]));
}

class NormContractorImpl final : public Contractor {
 public:
  std::string name() const override { return "norm"; }
  bool Contract(IVec& X, const ContractContext& ctx) const override {
    const Region& r = ctx.region;
    const int k = r.NormDims();
    if (k == 0) return true;
    std::vector<F> rest;
    UpwardScope upward;
    const F outer2 = boost::numeric::square(F(r.outer));
    const F inner2 = r.kind == Region::Kind::kAnnulus ? boost::numeric::square(F(r.inner)) : F(0.0);
    // Two sweeps: a coordinate shrunk by the outer sphere can let the inner sphere cut another.
    for (int sweep = 0; sweep < 2; ++sweep) {
      SumsWithout(X, k, rest);
      for (int i = 0; i < k; ++i) {
        // x_i^2 <= outer^2 - rest_i.lower: |x_i| <= sqrt of its upper end.
        const F cap2 = outer2 - F(rest[i].lower());
        if (cap2.upper() < 0.0) return false;
        const double cap = sqrt(F(cap2.upper())).upper();
        double lo = std::max(X[i].lower(), -cap), hi = std::min(X[i].upper(), cap);
        if (!(lo <= hi)) return false;
        // x_i^2 >= inner^2 - rest_i.upper: |x_i| >= s with s a lower bound of its square root.
        // -(-a) computes a rounded down under upward rounding.
        const double need2 = -(F(rest[i].upper()) - inner2).upper();
        if (need2 > 0.0) {
          // One ulp below the square root (rounded up or to nearest): a lower bound of it.
          const double s_low = std::nextafter(std::sqrt(need2), 0.0);
          if (s_low > 0.0) {
            const bool neg_ok = lo <= -s_low, pos_ok = hi >= s_low;
            if (!neg_ok && !pos_ok) return false;
            if (!neg_ok) lo = std::max(lo, s_low);
            if (!pos_ok) hi = std::min(hi, -s_low);
          }
        }
        X[i] = Interval(lo, hi, true);
      }
    }
    return true;
  }
};

class MonotonicityContractorImpl final : public Contractor {
 public:
  std::string name() const override { return "monotonicity"; }
  bool Contract(IVec& X, const ContractContext& ctx) const override {
    const Region& r = ctx.region;
    if (!ctx.f.gradient || !r.constraints.empty()) return true;
    const int d = static_cast<int>(X.size());
    const IVec G = ctx.f.gradient(X);
    if (G.size() != d) return true;
    const int k = r.NormDims();
    for (int i = 0; i < d; ++i) {
      if (!IsFinite(G[i]) || Width(X[i]) == 0.0) continue;
      double v;
      if (G[i].lower() >= 0.0) v = X[i].upper();
      else if (G[i].upper() <= 0.0) v = X[i].lower();
      else continue;
      if (i < k && !FaceStaysInside(X, i, v, r)) continue;
      X[i] = Interval(v);
    }
    return true;
  }

 private:
  /// Every point of X and the region with x_i replaced by v is in the region (outward rounded).
  static bool FaceStaysInside(const IVec& X, int i, double v, const Region& r) {
    const int k = r.NormDims();
    UpwardScope upward;
    F rest(0.0);
    for (int j = 0; j < k; ++j)
      if (j != i) rest += boost::numeric::square(ToFast(X[j]));
    const F v2 = boost::numeric::square(F(v));
    const F xi2 = boost::numeric::square(ToFast(X[i]));
    // |x'|^2 - |x|^2 = v^2 - x_i^2. Outer sphere: fine when v^2 <= x_i^2 on all of X_i, else the
    // whole moved box must lie in the ball.
    const bool outer_ok = v2.upper() <= xi2.lower() ||
                          (rest + v2).upper() <= boost::numeric::square(F(r.outer)).lower();
    if (!outer_ok) return false;
    if (r.kind != Region::Kind::kAnnulus || r.inner <= 0.0) return true;
    return v2.lower() >= xi2.upper() || (rest + v2).lower() >= boost::numeric::square(F(r.inner)).upper();
  }
};

class BoundContractorImpl final : public Contractor {
 public:
  std::string name() const override { return "bound"; }
  bool Contract(IVec& X, const ContractContext& ctx) const override {
    const double lo = ctx.lower_bound;
    if (!std::isfinite(lo) || !ctx.f.gradient) return true;
    const int d = static_cast<int>(X.size());
    const IVec G = ctx.f.gradient(X);
    if (G.size() != d) return true;
    Vec c(d);
    for (int i = 0; i < d; ++i) c[i] = Mid(X[i]);
    Interval fc;
    if (ctx.f.at_point) {
      fc = ctx.f.at_point(c);
    } else {
      IVec pb(d);
      for (int i = 0; i < d; ++i) pb[i] = Interval(c[i]);
      fc = ctx.f.enclose(pb);
    }
    if (!IsFinite(fc)) return true;
    UpwardScope upward;
    std::vector<double> s(d);
    F S(0.0);
    for (int i = 0; i < d; ++i) {
      if (!IsFinite(G[i])) return true;
      s[i] = (ToFast(G[i]) * (ToFast(X[i]) - F(c[i]))).upper();
      S += F(s[i]);
    }
    for (int i = 0; i < d; ++i) {
      const double a = G[i].lower(), b = G[i].upper();
      if (!(a > 0.0 || b < 0.0) || Width(X[i]) == 0.0) continue;
      // f(x) >= lo needs max_{g in G_i} g (x_i - c_i) >= t, t a lower bound of
      // lo - f(c) - sum_{j != i} sup G_j (X_j - c_j).
      const double t = -((F(fc.upper()) + (S - F(s[i]))) - F(lo)).upper();
      double lo_i = X[i].lower(), hi_i = X[i].upper();
      if (a > 0.0) {
        const double dmin = (F(t) / F(t >= 0.0 ? b : a)).lower();
        lo_i = std::max(lo_i, (F(c[i]) + F(dmin)).lower());
      } else {
        const double dmax = (F(t) / F(t >= 0.0 ? a : b)).upper();
        hi_i = std::min(hi_i, (F(c[i]) + F(dmax)).upper());
      }
      if (!(lo_i <= hi_i)) return false;  // f < lo on all of X
      X[i] = Interval(lo_i, hi_i, true);
    }
    return true;
  }
};

}  // namespace

std::shared_ptr<const Contractor> BoundContractor() { return std::make_shared<BoundContractorImpl>(); }

std::shared_ptr<const Contractor> NormContractor() { return std::make_shared<NormContractorImpl>(); }
std::shared_ptr<const Contractor> MonotonicityContractor() {
  return std::make_shared<MonotonicityContractorImpl>();
}

}  // namespace fbv::bounds

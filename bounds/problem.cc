#include "bounds/problem.h"

#include <limits>
#include <stdexcept>

namespace fbv::bounds {

Mat Problem::InputMatrix(const Vec& /*x*/) const {
  throw std::logic_error("Problem::InputMatrix: problem '" + name() + "' is not control-affine");
}

std::optional<IMat> Problem::JacobianFu(const IVec& /*x*/, const IVec& /*u*/) const {
  return std::nullopt;
}

Interval Problem::EncloseGradientNorm(const IVec& box) const {
  const std::vector<IVec> grads = EncloseGradients(box);
  if (grads.empty()) return Interval::empty();
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (const IVec& g : grads) {
    Interval q(0.0);
    for (int i = 0; i < g.size(); ++i) q += Square(g[i]);
    const Interval nrm = sqrt(q);
    if (IsEmpty(nrm)) return Interval::empty();
    lo = std::min(lo, nrm.lower());
    hi = std::max(hi, nrm.upper());
  }
  return Interval(lo, hi);
}

std::optional<IMat> Problem::EncloseHessian(const IVec& /*box*/) const { return std::nullopt; }

double Problem::DecayRateLowerBound(const IVec& /*box*/) const {
  return -std::numeric_limits<double>::infinity();
}

double Problem::FiniteStepRateLowerBound(const IVec& /*box*/, const Interval& /*delta*/) const {
  return -std::numeric_limits<double>::infinity();
}

Interval Problem::EncloseDini(const IVec& box, const IVec& ubox) const {
  const IVec f = F(box, ubox);
  const std::vector<IVec> grads = EncloseGradients(box);
  if (grads.empty()) return Interval::empty();
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (const IVec& g : grads) {
    Interval d(0.0);
    for (int i = 0; i < g.size(); ++i) d += g[i] * f[i];
    if (IsEmpty(d)) return d;
    lo = std::min(lo, d.lower());
    hi = std::max(hi, d.upper());
  }
  return Interval(lo, hi);
}

Vec Problem::ExactFlow(const Vec&, const Vec&, const Vec&, double) const {
  throw std::logic_error("Problem::ExactFlow: problem '" + name() + "' has no closed-form flow");
}

}  // namespace fbv::bounds

#include "bounds/problem.h"

#include <stdexcept>

namespace fbv::bounds {

Mat Problem::InputMatrix(const Vec& /*x*/) const {
  throw std::logic_error("Problem::InputMatrix: problem '" + name() + "' is not control-affine");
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

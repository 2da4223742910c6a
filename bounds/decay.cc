#include "bounds/decay.h"

#include <cmath>
#include <limits>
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
  const std::vector<Interval>& ubox = p.input_box();
  const int m = p.m();
  out.u = Vec::Zero(m);
  if (out.clf.active_gradients.empty()) {
    out.w = out.dini = kNaN;
    return out;
  }
  double best = std::numeric_limits<double>::infinity();
  if (p.control_affine()) {
    out.exact = true;
    const Vec f0 = p.F(x, Vec::Zero(m));
    const Mat B = p.InputMatrix(x);
    for (std::size_t i = 0; i < out.clf.active_gradients.size(); ++i) {
      const Vec& g = out.clf.active_gradients[i];
      const Vec c = B.transpose() * g;
      Vec u(m);
      for (int j = 0; j < m; ++j) {
        if (c[j] > 0.0) u[j] = ubox[j].lower();
        else if (c[j] < 0.0) u[j] = ubox[j].upper();
        else u[j] = Mid(ubox[j]);
      }
      const double d = g.dot(f0) + c.dot(u);
      if (d < best) {
        best = d;
        out.u = u;
        out.active_index = static_cast<int>(i);
      }
    }
  } else {
    out.exact = false;
    for (const Vec& u : CandidateInputs(ubox)) {
      const Vec f = p.F(x, u);
      for (std::size_t i = 0; i < out.clf.active_gradients.size(); ++i) {
        const double d = out.clf.active_gradients[i].dot(f);
        if (d < best) {
          best = d;
          out.u = u;
          out.active_index = static_cast<int>(i);
        }
      }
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

}  // namespace fbv::bounds

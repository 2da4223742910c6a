#include "bounds/problem.h"

#include "bounds/numeric.h"

#include <limits>
#include <stdexcept>

namespace fbv::bounds {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool AllFinite(const IMat& M) {
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j)
      if (!IsFinite(M(i, j))) return false;
  return true;
}

}  // namespace

bool System::control_affine() const { return FindCapability<ControlAffine>(*this) != nullptr; }

Mat System::InputMatrix(const Vec& x) const {
  if (const auto* c = FindCapability<ControlAffine>(*this)) return c->InputMatrix(x);
  throw std::logic_error("System::InputMatrix: the system is not control-affine (no ControlAffine capability)");
}

std::optional<IMat> System::JacobianFu(const IVec& x, const IVec& u) const {
  const auto* c = FindCapability<JacobianFuEnclosure>(*this);
  if (c == nullptr) return std::nullopt;
  IMat J = c->JacobianFu(x, u);
  if (!AllFinite(J)) return std::nullopt;
  return J;
}

std::vector<PieceEnclosure> Problem::EnclosePieces(const IVec& box) const {
  std::vector<PieceEnclosure> out;
  const Interval value = EncloseL(box);
  if (IsEmpty(value)) return out;
  std::vector<IVec> grads = EncloseGradients(box);
  for (IVec& g : grads) out.push_back({value, std::move(g), std::nullopt});
  if (out.size() == 1) out.front().hessian = EncloseHessian(box);
  return out;
}

Interval Problem::EncloseGradientNorm(const IVec& box) const {
  if (const auto* c = FindCapability<GradientNormEnclosure>(*this)) return c->EncloseGradientNorm(box);
  const std::vector<IVec> grads = EncloseGradients(box);
  if (grads.empty()) return Interval::empty();
  double lo = kInf;
  double hi = -kInf;
  for (const IVec& g : grads) {
    const Interval nrm = Norm(g);
    if (IsEmpty(nrm)) return Interval::empty();
    lo = std::min(lo, nrm.lower());
    hi = std::max(hi, nrm.upper());
  }
  return Interval(lo, hi);
}

std::optional<IMat> Problem::EncloseHessian(const IVec& box) const {
  const auto* c = FindCapability<ClfHessian>(*this);
  if (c == nullptr) return std::nullopt;
  IMat H = c->EncloseHessian(box);
  if (!AllFinite(H)) return std::nullopt;
  return H;
}

double Problem::DecayRateLowerBound(const IVec& box) const {
  if (const auto* c = FindCapability<DecayRateFeedback>(*this)) return c->DecayRateLowerBound(box);
  return -kInf;
}

double Problem::FiniteStepRateLowerBound(const IVec& box, const Interval& delta) const {
  if (const auto* c = FindCapability<FiniteStepRateBound>(*this)) return c->FiniteStepRateLowerBound(box, delta);
  return -kInf;
}

Interval Problem::EncloseDini(const IVec& box, const IVec& ubox) const {
  const IVec f = F(box, ubox);
  const std::vector<IVec> grads = EncloseGradients(box);
  if (grads.empty()) return Interval::empty();
  double lo = kInf;
  double hi = -kInf;
  for (const IVec& g : grads) {
    const Interval d = Dot(g, f);
    if (IsEmpty(d)) return d;
    lo = std::min(lo, d.lower());
    hi = std::max(hi, d.upper());
  }
  return Interval(lo, hi);
}

bool Problem::has_exact_flow() const { return FindCapability<bounds::ExactFlow>(*this) != nullptr; }

Vec Problem::ExactFlow(const Vec& x, const Vec& u, const Vec& q, double t) const {
  if (const auto* c = FindCapability<bounds::ExactFlow>(*this)) return c->Flow(x, u, q, t);
  throw std::logic_error("Problem::ExactFlow: problem '" + name() + "' has no closed-form flow (ExactFlow capability)");
}

}  // namespace fbv::bounds

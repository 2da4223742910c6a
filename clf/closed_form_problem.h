#pragma once
/// @file
/// A bounds::Problem for a closed-form CLF L(x) and dynamics f(x, u) written once as templates
/// over the scalar. Gradients come from the dual type (bounds/dual.h): over a box they are
/// Clarke-gradient enclosures, also where L has abs/min/max kinks (the dual takes the hull of both
/// sides wherever the kink may lie in the box).
///
/// A Model provides:
///   static constexpr int kN, kM;                       state and input dimension
///   template <typename T> static std::array<T, kN> F(const std::array<T, kN>&, const std::array<T, kM>&);
///   template <typename T> static T L(const std::array<T, kN>&);
/// and the constructor arguments give name, description, input box, control-affinity and
/// defaults.
///
/// Double gradient at a kink: EvalL returns one active gradient, the midpoint of the interval dual
/// gradient at the point (an element of the Clarke gradient; 0 for |x| at 0). For a convex kink
/// such as |x| at 0 the lower Dini derivative is max, not min, over the Clarke gradient, so the
/// Danskin formula of bounds/decay.h is only exact at smooth points of such models (at x = 0 of
/// E3 both give w(0) = 0).

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bounds/dual.h"
#include "bounds/problem.h"

namespace fbv::clf {

template <typename Model>
class ClosedFormProblem : public bounds::Problem,
                          public bounds::ControlAffine,
                          public bounds::JacobianFuEnclosure,
                          public bounds::ClfHessian {
 public:
  static constexpr int kN = Model::kN;
  static constexpr int kM = Model::kM;

  ClosedFormProblem(std::string name, std::string description, std::vector<bounds::Interval> ubox,
                    bool control_affine, bounds::ProblemDefaults defaults)
      : name_(std::move(name)), description_(std::move(description)), ubox_(std::move(ubox)),
        control_affine_(control_affine), defaults_(defaults) {}

  std::string name() const override { return name_; }
  std::string description() const override { return description_; }
  int n() const override { return kN; }
  int m() const override { return kM; }
  const std::vector<bounds::Interval>& input_box() const override { return ubox_; }
  /// ControlAffine when constructed with control_affine = true.
  bool Provided(const bounds::ControlAffine*) const override { return control_affine_; }
  /// ClfHessian for models that declare kSmoothL (see EncloseHessian).
  bool Provided(const bounds::ClfHessian*) const override { return HasSmoothL(); }
  bounds::ProblemDefaults defaults() const override { return defaults_; }

  bounds::Vec F(const bounds::Vec& x, const bounds::Vec& u) const override {
    const auto f = Model::template F<double>(Arr<double, kN>(x), Arr<double, kM>(u));
    return ToVec<double>(f);
  }
  bounds::IVec F(const bounds::IVec& x, const bounds::IVec& u) const override {
    const auto f = Model::template F<bounds::Interval>(Arr<bounds::Interval, kN>(x), Arr<bounds::Interval, kM>(u));
    return ToVec<bounds::Interval>(f);
  }
  bounds::IMat JacobianFx(const bounds::IVec& x, const bounds::IVec& u) const override {
    using D = bounds::Dual<bounds::Interval, kN>;
    std::array<D, kN> xd;
    std::array<D, kM> ud;
    for (int i = 0; i < kN; ++i) xd[i] = D::Variable(x[i], i);
    for (int j = 0; j < kM; ++j) ud[j] = D(u[j]);
    const auto f = Model::template F<D>(xd, ud);
    bounds::IMat J(kN, kN);
    for (int r = 0; r < kN; ++r)
      for (int c = 0; c < kN; ++c) J(r, c) = f[r].d[c];
    return J;
  }
  bounds::IMat JacobianFu(const bounds::IVec& x, const bounds::IVec& u) const override {
    using D = bounds::Dual<bounds::Interval, kM>;
    std::array<D, kN> xd;
    std::array<D, kM> ud;
    for (int i = 0; i < kN; ++i) xd[i] = D(x[i]);
    for (int j = 0; j < kM; ++j) ud[j] = D::Variable(u[j], j);
    const auto f = Model::template F<D>(xd, ud);
    bounds::IMat J(kN, kM);
    for (int r = 0; r < kN; ++r)
      for (int c = 0; c < kM; ++c) J(r, c) = f[r].d[c];
    return J;
  }
  /// The Hessian by second-order forward differentiation (a dual over the interval dual), for
  /// models that declare `static constexpr bool kSmoothL = true` (L is C^2 everywhere: no abs,
  /// min, max or sqrt of a quantity that may vanish); empty entries for the others (which do not
  /// provide the capability).
  bounds::IMat EncloseHessian(const bounds::IVec& box) const override {
    if constexpr (HasSmoothL()) {
      using D1 = bounds::Dual<bounds::FastInterval, kN>;
      using D2 = bounds::Dual<D1, kN>;
      bounds::UpwardScope upward;
      std::array<D2, kN> xd;
      for (int i = 0; i < kN; ++i) {
        const D1 xi = D1::Variable(bounds::ToFast(box[i]), i);
        xd[i] = D2::Variable(xi, i);
      }
      const D2 l = Model::template L<D2>(xd);
      bounds::IMat H(kN, kN);
      for (int i = 0; i < kN; ++i)
        for (int j = 0; j < kN; ++j) H(i, j) = bounds::ToInterval(l.d[i].d[j]);
      return H;
    } else {
      return bounds::IMat::Constant(kN, kN, bounds::Interval::empty());
    }
  }
  bounds::Mat InputMatrix(const bounds::Vec& x) const override {
    using D = bounds::Dual<double, kM>;
    std::array<D, kN> xd;
    std::array<D, kM> ud;
    for (int i = 0; i < kN; ++i) xd[i] = D(x[i]);
    for (int j = 0; j < kM; ++j) ud[j] = D::Variable(0.0, j);
    const auto f = Model::template F<D>(xd, ud);
    bounds::Mat B(kN, kM);
    for (int r = 0; r < kN; ++r)
      for (int c = 0; c < kM; ++c) B(r, c) = f[r].d[c];
    return B;
  }

  bounds::ClfPoint EvalL(const bounds::Vec& x) const override {
    bounds::ClfPoint p;
    p.value = L(x);
    const bounds::IVec g = GradientOver(ToIVec(x));
    bounds::Vec gd(kN);
    for (int i = 0; i < kN; ++i) gd[i] = bounds::Mid(g[i]);
    p.active_gradients.push_back(gd);
    return p;
  }
  double L(const bounds::Vec& x) const override { return Model::template L<double>(Arr<double, kN>(x)); }

  /// Natural enclosure intersected with the mean-value form L(xm) + grad(X) . (X - xm), in
  /// FastInterval inside one UpwardScope.
  bounds::Interval EncloseL(const bounds::IVec& box) const override {
    using bounds::FastInterval;
    const bounds::IVec g = GradientOver(box);
    bounds::UpwardScope upward;
    std::array<FastInterval, kN> xb, xm;
    for (int i = 0; i < kN; ++i) {
      if (box.size() != kN)
        throw std::invalid_argument("box of dimension " + std::to_string(box.size()) + ", expected " +
                                    std::to_string(kN));
      xb[i] = bounds::ToFast(box[i]);
      xm[i] = FastInterval(bounds::Mid(box[i]));
    }
    const FastInterval natural = Model::template L<FastInterval>(xb);
    if (bounds::IsEmpty(natural)) return bounds::Interval::empty();
    FastInterval mv = Model::template L<FastInterval>(xm);
    for (int i = 0; i < kN; ++i) mv += bounds::ToFast(g[i]) * (xb[i] - xm[i]);
    if (!bounds::IsFinite(mv)) return bounds::ToInterval(natural);
    const double lo = std::max(natural.lower(), mv.lower()), hi = std::min(natural.upper(), mv.upper());
    return lo <= hi ? bounds::Interval(lo, hi) : bounds::ToInterval(natural);
  }
  std::vector<bounds::IVec> EncloseGradients(const bounds::IVec& box) const override {
    return {GradientOver(box)};
  }

 protected:
  /// Clarke-gradient enclosure over a box, by the interval dual.
  virtual bounds::IVec GradientOver(const bounds::IVec& box) const {
    using D = bounds::Dual<bounds::FastInterval, kN>;
    bounds::UpwardScope upward;
    std::array<D, kN> xd;
    for (int i = 0; i < kN; ++i) xd[i] = D::Variable(bounds::ToFast(box[i]), i);
    const D l = Model::template L<D>(xd);
    bounds::IVec g(kN);
    for (int i = 0; i < kN; ++i) g[i] = bounds::ToInterval(l.d[i]);
    return g;
  }

  static constexpr bool HasSmoothL() {
    if constexpr (requires { Model::kSmoothL; }) return Model::kSmoothL;
    else return false;
  }

  template <typename T, int K, typename V>
  static std::array<T, K> Arr(const V& v) {
    if (v.size() != K)
      throw std::invalid_argument("vector of dimension " + std::to_string(v.size()) + ", expected " +
                                  std::to_string(K));
    std::array<T, K> a;
    for (int i = 0; i < K; ++i) a[i] = T(v[i]);
    return a;
  }
  template <typename T, std::size_t K>
  static Eigen::Matrix<T, Eigen::Dynamic, 1> ToVec(const std::array<T, K>& a) {
    Eigen::Matrix<T, Eigen::Dynamic, 1> v(static_cast<int>(K));
    for (std::size_t i = 0; i < K; ++i) v[static_cast<int>(i)] = a[i];
    return v;
  }
  static bounds::IVec ToIVec(const bounds::Vec& x) {
    bounds::IVec b(x.size());
    for (int i = 0; i < x.size(); ++i) b[i] = bounds::Interval(x[i]);
    return b;
  }

 private:
  std::string name_, description_;
  std::vector<bounds::Interval> ubox_;
  bool control_affine_;
  bounds::ProblemDefaults defaults_;
};

}  // namespace fbv::clf

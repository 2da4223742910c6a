#pragma once
// ENDI with the ClosedFormFlow capability of bounds/flow/flow_enclosure.h: the exact flow of
// docs/theory.md 6.4 at q = 0 (clf::endi::ExactFlow over intervals) and its Jacobian by forward
// differentiation over intervals (bounds/dual.h). For the local construction's tests and bench
// until the built-in ENDI carries an interval exact-flow capability of its own.
#include "bounds/dual.h"
#include "bounds/flow/flow_enclosure.h"
#include "clf/endi.h"
#include "clf/endi_problem.h"

namespace fbv::test {

class EndiWithClosedFormFlow : public clf::EndiProblem, public bounds::flow::ClosedFormFlow {
 public:
  bounds::IVec EncloseNominalFlow(const bounds::IVec& x, const bounds::IVec& u,
                                  const bounds::Interval& t) const override {
    using bounds::Interval;
    clf::endi::State<Interval> xs, q;
    clf::endi::Input<Interval> us;
    for (int i = 0; i < 5; ++i) xs[i] = x[i], q[i] = Interval(0.0);
    for (int j = 0; j < 2; ++j) us[j] = u[j];
    const auto r = clf::endi::ExactFlow(xs, us, q, t);
    bounds::IVec out(5);
    for (int i = 0; i < 5; ++i) out[i] = r[i];
    return out;
  }
  bounds::IMat EncloseNominalFlowJacobian(const bounds::IVec& x, const bounds::IVec& u,
                                          const bounds::Interval& t) const override {
    using D = bounds::Dual<bounds::Interval, 5>;
    clf::endi::State<D> xs, q;
    clf::endi::Input<D> us;
    for (int i = 0; i < 5; ++i) xs[i] = D::Variable(x[i], i), q[i] = D(bounds::Interval(0.0));
    for (int j = 0; j < 2; ++j) us[j] = D(u[j]);
    const auto r = clf::endi::ExactFlow(xs, us, q, D(t));
    bounds::IMat J(5, 5);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) J(i, j) = r[i].d[j];
    return J;
  }
};

}  // namespace fbv::test

#include "clf/examples.h"

#include "clf/closed_form_problem.h"

namespace fbv::clf {

namespace {
bounds::ProblemDefaults Section8Defaults() {
  bounds::ProblemDefaults d;
  d.S = 1.0;
  d.s = 0.4;
  d.delta = 0.1;
  d.r = 0.1;
  d.alpha = 0.1;
  return d;
}
std::vector<bounds::Interval> UnitBox(int m) { return std::vector<bounds::Interval>(m, bounds::Interval(-1.0, 1.0)); }
}  // namespace

std::unique_ptr<bounds::Problem> MakeE1Problem() {
  return std::make_unique<ClosedFormProblem<E1Model>>(
      "e1", "E1 (docs/theory.md 8): x' = u, U = [-1,1], L(x) = x^2 (w = 2|x|)", UnitBox(1), true, Section8Defaults());
}
std::unique_ptr<bounds::Problem> MakeE2Problem() {
  return std::make_unique<ClosedFormProblem<E2Model>>(
      "e2", "E2 (docs/theory.md 8): x' = x/2 + u, U = [-1,1], L(x) = x^2 (w = 2|x| - x^2 for |x| < 2)", UnitBox(1), true,
      Section8Defaults());
}
std::unique_ptr<bounds::Problem> MakeE3Problem() {
  return std::make_unique<ClosedFormProblem<E3Model>>(
      "e3", "E3 (docs/theory.md 8): x' = u, U = [-1,1], L(x) = |x| (decay 1 off 0)", UnitBox(1), true, Section8Defaults());
}
std::unique_ptr<bounds::Problem> MakeE4Problem() {
  return std::make_unique<ClosedFormProblem<E4Model>>(
      "e4", "E4 (docs/theory.md 8): x' = A x + u, A = [[0,1],[-1,0]], U = [-1,1]^2, L(x) = x1^2 + x2^2 (w = 2|x|_1)",
      UnitBox(2), true, Section8Defaults());
}

}  // namespace fbv::clf

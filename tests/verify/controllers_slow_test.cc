// The whole feedbacks, structured against Ipopt, on the states the closed loop visits: for each
// method, 1,000 measured states x(k delta) + e_k of ENDI runs at delta = 0.5 (docs/reproduction.md,
// DiA and InfC at delta = 0.5). controllers_test.cc cross-checks the sub-problems on random
// states; here the inputs themselves must agree to Ipopt's tolerance. Slow (Ipopt, ~5 solves per
// state), hence its own executable with the "slow" label.
#include <gtest/gtest.h>

#include <iostream>

#include "clf/registry.h"
#include "verify/controller_crosscheck.h"

namespace fbv::verify {
namespace {

/// 800 states of 20 noise-free runs over T = 20 (40 steps each; they include the runs that leave
/// the initial sublevel set) and 200 of 20 runs with ebar = qbar = 0.1 over T = 5.
std::vector<Vec> ClosedLoopStates(const bounds::Problem& problem, Method method) {
  std::vector<Vec> states;
  for (const double noise : {0.0, 0.1}) {
    SimulationOptions o;
    o.method = method;
    o.controller.delta = 0.5;
    o.ebar = o.qbar = noise;
    o.T = noise == 0 ? 20 : 5;
    o.threads = 2;
    const std::vector<Vec> s = MeasuredStates(o, Simulate(problem, o));
    states.insert(states.end(), s.begin(), s.end());
  }
  return states;
}

void CrossCheck(Method method) {
  const auto p = clf::MakeProblem("endi");
  const std::vector<Vec> states = ClosedLoopStates(*p, method);
  ControllerParams params;
  params.delta = 0.5;
  const CrossCheckResult r = CrossCheckControllers(*p, method, params, states);
  std::cout << MethodName(method) << ": " << r.states << " states, inputs agree " << r.inputs_agree
            << " (max |du| " << r.max_input_difference_agreeing << "), ties " << r.ties
            << ", search differences " << r.search_differences << " (Ipopt better " << r.ipopt_better
            << ")\n";
  ASSERT_GE(r.states, 1000);
  EXPECT_LE(r.max_input_difference_agreeing, 1e-6);
  EXPECT_GE(r.inputs_agree, r.states * 98 / 100);
  EXPECT_LE(r.search_differences, r.states / 100);
  EXPECT_LE(r.ipopt_better, r.states / 200);
}

TEST(ControllersSlowTest, DiaInputsAgreeWithIpoptOnClosedLoopStates) { CrossCheck(Method::kDia); }
TEST(ControllersSlowTest, ObcInputsAgreeWithIpoptOnClosedLoopStates) { CrossCheck(Method::kObc); }
TEST(ControllersSlowTest, InfcInputsAgreeWithIpoptOnClosedLoopStates) { CrossCheck(Method::kInfc); }

}  // namespace
}  // namespace fbv::verify

#include "verify/controller_crosscheck.h"

#include <cmath>

namespace fbv::verify {

namespace {

/// The value of the non-convex sub-problem that fixes the input.
double SubproblemValue(Method method, const ControlStep& step) {
  switch (method) {
    case Method::kDia: return step.V_r;
    case Method::kObc: return step.objective;
    case Method::kInfc: return step.L_alpha;
  }
  return step.objective;
}

bool Close(double a, double b, double tol) { return std::abs(a - b) <= tol * (1 + std::abs(a)); }

}  // namespace

CrossCheckResult CrossCheckControllers(const bounds::Problem& problem, Method method,
                                       const ControllerParams& params,
                                       const std::vector<Vec>& states,
                                       const CrossCheckTolerances& tol) {
  ControllerParams structured = params, general = params;
  structured.path = SolverPath::kStructured;
  general.path = SolverPath::kGeneral;
  CrossCheckResult result;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const ControlStep s = MakeController(problem, method, structured)->Compute(states[i]);
    const ControlStep g = MakeController(problem, method, general)->Compute(states[i]);
    ++result.states;
    const double du = (s.u - g.u).lpNorm<Eigen::Infinity>();
    if (du <= tol.input) {
      ++result.inputs_agree;
      result.max_input_difference_agreeing = std::max(result.max_input_difference_agreeing, du);
      continue;
    }
    result.disagreeing.push_back(static_cast<int>(i));
    const double vs = SubproblemValue(method, s), vg = SubproblemValue(method, g);
    if (Close(vs, vg, tol.value) && Close(s.objective, g.objective, tol.value)) {
      ++result.ties;
    } else {
      ++result.search_differences;
      result.ipopt_better += vg < vs;
    }
  }
  return result;
}

std::vector<Vec> MeasuredStates(const SimulationOptions& options, const SimulationResult& result) {
  std::vector<Vec> states;
  for (std::size_t run = 0; run < result.runs.size(); ++run) {
    const std::vector<Vec>& samples = result.runs[run].samples;
    // The last sample has no control step after it.
    for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
      const int n = static_cast<int>(samples[k].size());
      states.push_back(samples[k] + options.ebar * NoiseSample(n, options.seed, static_cast<int>(run),
                                                               static_cast<int>(k), 0,
                                                               options.noise_on_sphere));
    }
  }
  return states;
}

}  // namespace fbv::verify

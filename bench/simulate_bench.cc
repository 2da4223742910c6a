// Closed-loop sample-and-hold runs of ENDI (docs/theory.md 6): one run = 20 s of simulated time from
// the paper's initial state (-1, 0.5, 0.2, 0.1, 0.1), structured (thread-safe) controllers.
// The OBC run at delta = 0.25 is the one compared with scripts/scipy_obc_reference.py.
#include <benchmark/benchmark.h>

#include "clf/registry.h"
#include <limits>

#include "verify/controllers.h"
#include "verify/empirical_limit.h"
#include "verify/simulate.h"

namespace {

using fbv::verify::Method;

/// One run of T = 20; `random_state` >= 0 starts from that seeded state of norm S (seed 1) instead
/// of the paper's (state 8 escapes under DiA and InfC at delta = 0.5, docs/reproduction.md 3).
void RunOne(benchmark::State& state, Method method, double delta, fbv::verify::SolverPath path,
            int random_state = -1, double divergence_L = std::numeric_limits<double>::infinity()) {
  const auto problem = fbv::clf::MakeProblem("endi");
  fbv::verify::SimulationOptions opt;
  opt.method = method;
  opt.controller.delta = delta;
  opt.controller.path = path;
  opt.runs = 1;
  opt.T = 20;
  opt.divergence_L = divergence_L;
  if (random_state >= 0)
    opt.initial_states = {fbv::verify::InitialStates(5, problem->defaults().S, random_state + 1, 1).back()};
  for (auto _ : state) {
    const auto result = fbv::verify::Simulate(*problem, opt);
    benchmark::DoNotOptimize(result.M);
  }
  state.counters["steps"] = 20.0 / delta;
}

void BM_ObcRunEndiDelta025(benchmark::State& s) {
  RunOne(s, Method::kObc, 0.25, fbv::verify::SolverPath::kStructured);
}
void BM_ObcRunEndiDelta05(benchmark::State& s) {
  RunOne(s, Method::kObc, 0.5, fbv::verify::SolverPath::kStructured);
}
void BM_DiaRunEndiDelta025(benchmark::State& s) {
  RunOne(s, Method::kDia, 0.25, fbv::verify::SolverPath::kStructured);
}
void BM_InfcRunEndiDelta025(benchmark::State& s) {
  RunOne(s, Method::kInfc, 0.25, fbv::verify::SolverPath::kStructured);
}
void BM_DiaRunEndiDelta05(benchmark::State& s) {
  RunOne(s, Method::kDia, 0.5, fbv::verify::SolverPath::kStructured);
}
void BM_InfcRunEndiDelta05(benchmark::State& s) {
  RunOne(s, Method::kInfc, 0.5, fbv::verify::SolverPath::kStructured);
}
void BM_DiaRunEndiDelta05Escaping(benchmark::State& s) {
  RunOne(s, Method::kDia, 0.5, fbv::verify::SolverPath::kStructured, 8);
}
void BM_InfcRunEndiDelta05Escaping(benchmark::State& s) {
  RunOne(s, Method::kInfc, 0.5, fbv::verify::SolverPath::kStructured, 8);
}
void BM_InfcRunEndiDelta05EscapingStopped(benchmark::State& s) {
  RunOne(s, Method::kInfc, 0.5, fbv::verify::SolverPath::kStructured, 8, 1e4);
}
void BM_ObcRunEndiDelta025WorstCase(benchmark::State& state) {
  const auto problem = fbv::clf::MakeProblem("endi");
  fbv::verify::SimulationOptions opt;
  opt.controller.delta = 0.25;
  opt.runs = 1;
  opt.ebar = opt.qbar = 0.01;
  opt.worst_case_noise = true;
  for (auto _ : state) benchmark::DoNotOptimize(fbv::verify::Simulate(*problem, opt).M);
}
/// The empirical delta limit of OBC on E1 (ebar = 0.05, qbar = 0.1, 4 runs, T = 40).
void BM_EmpiricalDeltaLimitE1(benchmark::State& state) {
  const auto problem = fbv::clf::MakeProblem("e1");
  fbv::verify::EmpiricalLimitOptions o;
  o.simulation.ebar = 0.05, o.simulation.qbar = 0.1, o.simulation.T = 40, o.simulation.runs = 4;
  o.simulation.worst_case_noise = true;
  for (auto _ : state) benchmark::DoNotOptimize(fbv::verify::FindEmpiricalLimit(*problem, o).limit);
}

void BM_ObcRunEndiDelta025Ipopt(benchmark::State& s) {
  RunOne(s, Method::kObc, 0.25, fbv::verify::SolverPath::kGeneral);
}

void BM_ObcStepEndi(benchmark::State& state) {
  const auto problem = fbv::clf::MakeProblem("endi");
  fbv::bounds::Vec x(5);
  x << -1, 0.5, 0.2, 0.1, 0.1;
  double value = 0;
  for (auto _ : state) {
    auto u = fbv::verify::ObcInput(*problem, x, 0.25, fbv::verify::SolverPath::kStructured, {}, &value);
    benchmark::DoNotOptimize(u);
  }
}

BENCHMARK(BM_ObcRunEndiDelta025)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ObcRunEndiDelta05)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DiaRunEndiDelta025)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InfcRunEndiDelta025)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DiaRunEndiDelta05)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InfcRunEndiDelta05)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DiaRunEndiDelta05Escaping)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InfcRunEndiDelta05Escaping)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InfcRunEndiDelta05EscapingStopped)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ObcRunEndiDelta025WorstCase)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EmpiricalDeltaLimitE1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ObcRunEndiDelta025Ipopt)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_ObcStepEndi)->Unit(benchmark::kMicrosecond);

}  // namespace

// Closed-loop sample-and-hold runs of ENDI (docs/theory.md 6): one run = 20 s of simulated time from
// the paper's initial state (-1, 0.5, 0.2, 0.1, 0.1), structured (thread-safe) controllers.
// The OBC run at delta = 0.25 is the one compared with scripts/scipy_obc_reference.py.
#include <benchmark/benchmark.h>

#include "clf/registry.h"
#include "verify/controllers.h"
#include "verify/simulate.h"

namespace {

using fbv::verify::Method;

void RunOne(benchmark::State& state, Method method, double delta, fbv::verify::SolverPath path) {
  const auto problem = fbv::clf::MakeProblem("endi");
  fbv::verify::SimulationOptions opt;
  opt.method = method;
  opt.controller.delta = delta;
  opt.controller.path = path;
  opt.runs = 1;
  opt.T = 20;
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
BENCHMARK(BM_ObcRunEndiDelta025Ipopt)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_ObcStepEndi)->Unit(benchmark::kMicrosecond);

}  // namespace

// Time to the local sampled-data certificate (docs/theory.md 10.3, 10.6) and its admissible
// bounds: E1, x' = sin x + u (L = x^2, S = 0.8, s = 0.4, ebar = qbar = 0.05), the pendulum of
// examples/pendulum.yaml and ENDI (U = [-1, 1]^2, s = 0.2, a sublevel start level c). Counters:
// verdict (0 CERTIFIED, 1 REFUTED, 2 INCONCLUSIVE), delta, cells, gamma. Timing only, never a gate.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "bounds/constructions/local/local_construction.h"
#include "clf/registry.h"
#include "tests/clf/local_endi_flow.h"

namespace {

using fbv::bounds::Interval;
namespace local = fbv::bounds::local;

std::unique_ptr<fbv::bounds::Problem> FromYaml(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("fbv_local_bench_" + name + ".yaml");
  std::ofstream(path) << text;
  return fbv::clf::MakeProblem(path.string());
}

std::unique_ptr<fbv::bounds::Problem> Sin() {
  return FromYaml("sinx", "name: sinx\nstate: [x]\ninput: [u]\ninput_box: [[-1, 1]]\n"
                          "dynamics:\n  - sin(x) + u\nclf:\n  expression: x^2\n"
                          "defaults: {S: 0.8, s: 0.4, delta: 0.1}\n");
}

std::unique_ptr<fbv::bounds::Problem> Pendulum() {
  // The content of examples/pendulum.yaml.
  return FromYaml("pendulum", "name: pendulum\nstate: [x1, x2]\ninput: [u]\ninput_box: [[-1, 1]]\n"
                              "parameters: {a: 0.5}\ndynamics:\n  - x2\n  - -a*sin(x1) + u\n"
                              "clf:\n  expression: x1^2 + x1*x2 + x2^2\n"
                              "defaults: {S: 1.0, s: 0.4, delta: 0.1}\n");
}

local::LocalOptions Options(double S, double s, double delta, double ebar, double qbar) {
  local::LocalOptions o;
  o.S = Interval(S);
  o.s = Interval(s);
  o.delta = Interval(delta);
  o.ebar = Interval(ebar);
  o.qbar = Interval(qbar);
  return o;
}

void Report(benchmark::State& state, const local::LocalResult& r) {
  state.counters["verdict"] = static_cast<double>(r.result.certificate.verdict);
  state.counters["delta"] = r.result.delta.lower();
  state.counters["ebar"] = r.result.ebar.lower();
  state.counters["cells"] = static_cast<double>(r.table.cells.size());
  state.counters["gamma"] = r.gamma;
  state.counters["c"] = r.c;
  state.counters["ell"] = r.ell;
  state.counters["Delta_t"] = r.Delta_t;
  state.counters["target_sup"] = r.target_sup;
  state.counters["ell_s"] = r.ell_s;
  std::string label = r.result.certificate.reason;
  if (r.failing_L) label += " L in [" + std::to_string(r.failing_L->lower()) + ", " + std::to_string(r.failing_L->upper()) + "]";
  state.SetLabel(label);
}

void Certify(benchmark::State& state, const fbv::bounds::Problem& p, const local::LocalOptions& o) {
  local::LocalResult r;
  for (auto _ : state) r = local::CertifyLocal(p, o);
  Report(state, r);
}

void LargestDelta(benchmark::State& state, const fbv::bounds::Problem& p, const local::LocalOptions& o,
                  double lo, double hi) {
  std::optional<local::LocalResult> r;
  for (auto _ : state) r = local::LargestCertifiedDelta(p, o, lo, hi, 7);
  if (r) Report(state, *r);
  else state.counters["verdict"] = 2;
}

void BM_LocalE1(benchmark::State& state) {
  const auto p = fbv::clf::MakeProblem("e1");
  Certify(state, *p, Options(0.8, 0.4, 0.2, 0.05, 0.0));
}
void BM_LocalE1LargestDelta(benchmark::State& state) {
  const auto p = fbv::clf::MakeProblem("e1");
  LargestDelta(state, *p, Options(0.8, 0.4, 0.1, 0.05, 0.0), 0.01, 2.0);
}
void BM_LocalSin(benchmark::State& state) {
  const auto p = Sin();
  Certify(state, *p, Options(0.8, 0.4, 0.2, 0.05, 0.05));
}
void BM_LocalSinLargestDelta(benchmark::State& state) {
  const auto p = Sin();
  LargestDelta(state, *p, Options(0.8, 0.4, 0.1, 0.05, 0.05), 0.01, 2.0);
}
void BM_LocalSinAt(benchmark::State& state) {
  const auto p = Sin();
  Certify(state, *p, Options(0.8, 0.4, state.range(0) / 1000.0, 0.05, 0.05));
}
/// A point of the delta-versus-ebar curve: the largest certified delta at ebar = arg / 1000.
void BM_LocalSinCurve(benchmark::State& state) {
  const auto p = Sin();
  LargestDelta(state, *p, Options(0.8, 0.4, 0.1, state.range(0) / 1000.0, 0.05), 0.01, 2.0);
}
void BM_LocalPendulum(benchmark::State& state) {
  const auto p = Pendulum();
  Certify(state, *p, Options(1.0, 0.4, 0.1, 0.05, 0.05));
}
void BM_LocalPendulumLargestDelta(benchmark::State& state) {
  const auto p = Pendulum();
  local::LocalOptions o = Options(1.0, 0.4, 0.1, 0.05, 0.05);
  o.max_cells = 30000;
  LargestDelta(state, *p, o, 0.01, 0.5);
}
void BM_LocalPendulumAt(benchmark::State& state) {
  const auto p = Pendulum();
  local::LocalOptions o = Options(1.0, 0.4, state.range(0) / 1000.0, 0.05, 0.05);
  o.max_cells = state.range(1);
  Certify(state, *p, o);
}
void BM_LocalEndi(benchmark::State& state) {
  const fbv::test::EndiWithClosedFormFlow p;
  local::LocalOptions o = Options(0.0, 0.2, 0.25, 0.0, 0.0);
  o.c = state.range(0) / 1000.0;
  o.max_cells = state.range(1);
  o.check_S = false;
  Certify(state, p, o);
}

BENCHMARK(BM_LocalE1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LocalE1LargestDelta)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LocalSin)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LocalSinLargestDelta)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LocalSinAt)->Arg(250)->Arg(300)->Arg(400)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LocalSinCurve)->Arg(0)->Arg(20)->Arg(100)->Arg(150)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LocalPendulum)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LocalPendulumAt)->Args({100, 300})->Args({20, 30000})->Args({100, 30000})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LocalPendulumLargestDelta)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LocalEndi)->Args({20, 300})->Args({20, 20000})->Args({86, 20000})->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

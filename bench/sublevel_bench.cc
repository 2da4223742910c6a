// Timing of the sublevel-band construction (docs/theory.md 10.4) beside the paper's (never a
// gate): the largest certified delta (search_delta) on x' = sin x + u, the pendulum with a
// quadratic CLF, E1 and NI, with the paper's certified delta (the main job, delta unset) as
// counters. Set FBV_SUBLEVEL_TRACE=1 to see every trial.
//   build/bin/sublevel_bench --benchmark_filter=Sin
#include <benchmark/benchmark.h>

#include <limits>
#include <string>

#include "bounds/certify.h"
#include "bounds/constructions/sublevel/sublevel.h"
#include "clf/problem_file.h"
#include "clf/registry.h"

namespace {

using namespace fbv;

constexpr const char* kSin = R"(name: sin
state: [x]
input: [u]
input_box: [[-1, 1]]
dynamics:
  - sin(x) + u
clf:
  expression: x^2
defaults: {S: 0.8, s: 0.4, delta: 0.1}
)";

constexpr const char* kPendulum = R"(name: pendulum
state: [x1, x2]
input: [u]
input_box: [[-1, 1]]
parameters: {a: 0.5}
dynamics:
  - x2
  - -a*sin(x1) + u
clf:
  expression: x1^2 + x1*x2 + x2^2
defaults: {S: 1.0, s: 0.4, delta: 0.1}
)";

std::unique_ptr<bounds::Problem> Load(const std::string& which) {
  if (which == "sin") return clf::LoadProblemText(kSin, "sin.yaml");
  if (which == "pendulum") return clf::LoadProblemText(kPendulum, "pendulum.yaml");
  return clf::MakeProblem(which);
}

/// state.range(0): 0 sin (S 0.8, s 0.4, ehat = qhat = 0.05), 1 pendulum (S 1.2), 2 e1, 3 ni.
void BM_SublevelLargestDelta(benchmark::State& state) {
  static const char* names[] = {"sin", "pendulum", "e1", "ni"};
  const std::string which = names[state.range(0)];
  auto p = Load(which);
  bounds::CertifyOptions o;
  o.budget_seconds = 60.0;
  if (which == "sin") {
    o.S = bounds::Interval(0.8);
    o.s = bounds::Interval(0.4);
    o.ehat = bounds::Interval(0.05);
    o.qhat = bounds::Interval(0.05);
  }
  if (which == "pendulum") o.S = bounds::Interval(1.2);
  for (auto _ : state) {
    const bounds::CertifyResult paper = bounds::Certify(*p, o);
    state.counters["paper_delta"] =
        paper.certificate.verdict == bounds::Verdict::kCertified ? paper.delta.lower() : -1.0;
    state.counters["paper_ebar"] =
        paper.certificate.verdict == bounds::Verdict::kCertified ? paper.ebar.lower() : -1.0;
    bounds::CertifyOptions so = o;
    so.search_delta = true;
    std::vector<bounds::TradeoffPoint> curve;
    const bounds::SublevelConstruction sub;
    const bounds::ConstructionResult r = sub.RunWithTradeoff(*p, so, &curve);
    const bool ok = r.certificate.verdict == bounds::Verdict::kCertified;
    state.counters["sublevel_delta"] = ok ? r.delta.lower() : -1.0;
    state.counters["sublevel_ebar"] = ok ? r.ebar.lower() : -1.0;
    state.counters["sublevel_qbar"] = ok ? r.qbar.lower() : -1.0;
    state.counters["sublevel_seconds"] = r.seconds;
    state.counters["paper_seconds"] = paper.seconds;
    std::string label = which + ": paper " + bounds::ToString(paper.certificate.verdict) + ", sublevel " +
                        bounds::ToString(r.certificate.verdict) + " " + r.certificate.reason;
    for (const bounds::TradeoffPoint& t : curve)
      label += " | (" + std::to_string(t.delta.lower()) + ", " + std::to_string(t.ebar.lower()) + ", " +
               std::to_string(t.qbar.lower()) + ")";
    state.SetLabel(label);
  }
}
BENCHMARK(BM_SublevelLargestDelta)->DenseRange(0, 3)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

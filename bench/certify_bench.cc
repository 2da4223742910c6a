// Timing of the main job (never a gate): ENDI at the paper's S, ENDI --find-S, boxes per second.
//   build-*/bin/certify_bench --benchmark_filter=Paper
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "bounds/branch_and_bound.h"
#include "bounds/certify.h"
#include "bounds/progress.h"
#include "clf/registry.h"

namespace {

using namespace fbv;

/// Time to the verdict of `bounds-check --method obc --problem endi` (the paper's S; REFUTED by
/// a re-checked counterexample): counter "seconds" is the wall time of one certification.
void BM_CertifyEndiAtPapersS(benchmark::State& state) {
  auto p = clf::MakeProblem("endi");
  bounds::CertifyOptions o;  // the CLI defaults: method obc, budget 8 s, tol 1e-3
  for (auto _ : state) {
    const bounds::CertifyResult r = bounds::Certify(*p, o);
    state.counters["verdict"] = static_cast<double>(r.certificate.verdict);  // 0 C, 1 R, 2 I
    state.counters["wbar_lo"] = r.quantities.wbar.ok() ? r.quantities.wbar.enclosure.lower() : -1.0;
    state.counters["seconds"] = r.seconds;
    state.SetLabel(bounds::ToString(r.certificate.verdict) + " " + r.certificate.reason);
  }
}
BENCHMARK(BM_CertifyEndiAtPapersS)->Unit(benchmark::kSecond)->Iterations(3);

void BM_FindSEndi(benchmark::State& state) {
  auto p = clf::MakeProblem("endi");
  bounds::CertifyOptions o;
  o.budget_seconds = 20.0;
  for (auto _ : state) {
    const bounds::FindSResult r = bounds::FindS(*p, o, 240.0, 10);
    state.counters["S_max"] = r.S_max ? *r.S_max : -1.0;
    state.counters["trials"] = static_cast<double>(r.trials.size());
    state.counters["seconds"] = r.seconds;
    if (r.at_S_max && r.at_S_max->quantities.wbar.ok()) {
      const auto& w = r.at_S_max->quantities.wbar.enclosure;
      state.counters["wbar_rel_gap"] = (w.upper() - w.lower()) / std::abs(w.upper());
    }
    state.SetLabel(r.S_max ? "S_max found" : "no S certified: " + r.reason);
  }
}
BENCHMARK(BM_FindSEndi)->Unit(benchmark::kSecond)->Iterations(1);

/// Boxes per second of the branch and bound on sup L over the ball of radius S (ENDI, 5-D).
/// Arguments: box budget, parallel (0/1), progress (0: none, 1: a reporter that is enabled and
/// prints at its default rate into a sink that discards, as on a terminal).
void BM_BoxesPerSecondEndiLhat(benchmark::State& state) {
  auto p = clf::MakeProblem("endi");
  bounds::Objective f;
  f.enclose = [&p](const bounds::IVec& b) { return p->EncloseL(b); };
  bounds::BnbOptions o;
  o.max_boxes = state.range(0);
  o.rel_tol = 0.0;
  o.abs_tol = 0.0;
  o.max_seconds = 60.0;
  o.parallel = state.range(1) != 0;
  long boxes = 0;
  std::size_t printed = 0;
  bounds::Progress progress({.force = true, .sink = [&](std::string_view t) { printed += t.size(); }});
  if (state.range(2) != 0) o.progress = &progress;
  for (auto _ : state) {
    const bounds::BnbResult r = bounds::Maximize(f, bounds::Region::Ball(5, p->defaults().S), o);
    boxes += r.boxes_processed;
  }
  state.SetItemsProcessed(boxes);
  state.counters["progress_bytes"] = static_cast<double>(printed);
}
BENCHMARK(BM_BoxesPerSecondEndiLhat)
    ->Args({20000, 1, 0})
    ->Args({20000, 1, 1})
    ->Args({20000, 0, 0})
    ->Args({20000, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// Boxes per second of the branch and bound on ENDI with 1 and 2 worker threads (oneTBB limited
/// by tbb::global_control), for the search the quantities run: sup L over the ball of radius S with
/// the centred form (EncloseL and the Clarke-gradient hull of EncloseGradients per box).
void BM_BoxesPerSecondEndiThreads(benchmark::State& state) {
  auto p = clf::MakeProblem("endi");
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  bounds::Objective f;
  f.enclose = [&p](const bounds::IVec& b) { return p->EncloseL(b); };
  f.gradient = [&p](const bounds::IVec& b) {
    const std::vector<bounds::IVec> gs = p->EncloseGradients(b);
    bounds::IVec h = gs.empty() ? bounds::IVec() : gs[0];
    for (std::size_t k = 1; k < gs.size(); ++k)
      for (int i = 0; i < h.size(); ++i) h[i] = boost::numeric::hull(h[i], gs[k][i]);
    return h;
  };
  bounds::BnbOptions o;
  o.max_boxes = 20000;
  o.rel_tol = 0.0;
  o.abs_tol = 0.0;
  o.max_seconds = 60.0;
  o.parallel = state.range(0) > 1;
  long boxes = 0;
  for (auto _ : state) boxes += bounds::Maximize(f, bounds::Region::Ball(5, p->defaults().S), o).boxes_processed;
  state.SetItemsProcessed(boxes);
  state.counters["threads"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_BoxesPerSecondEndiThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The worst case for the reporter's overhead: a search whose boxes cost almost nothing
/// (sup of a 2-D quadratic), so the per-round progress update is the largest share.
void BM_BoxesPerSecondCheapObjective(benchmark::State& state) {
  bounds::Objective f;
  f.enclose = [](const bounds::IVec& b) { return -(bounds::Square(b[0]) + bounds::Square(b[1])) + b[0]; };
  bounds::BnbOptions o;
  o.max_boxes = 200000;
  o.rel_tol = 0.0;
  o.abs_tol = 0.0;
  o.min_width = 0.0;
  o.max_seconds = 60.0;
  o.parallel = false;
  bounds::Progress progress({.force = true, .sink = [](std::string_view) {}});
  if (state.range(0) != 0) o.progress = &progress;
  bounds::IVec box(2);
  box[0] = bounds::Interval(-1.0, 1.0);
  box[1] = bounds::Interval(-1.0, 1.0);
  long boxes = 0;
  for (auto _ : state) boxes += bounds::Maximize(f, bounds::Region::Box(box), o).boxes_processed;
  state.SetItemsProcessed(boxes);
}
BENCHMARK(BM_BoxesPerSecondCheapObjective)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

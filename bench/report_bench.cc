// Timing of the report renderers and of the progress reporter's hot path (bounds/progress.h).
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "bounds/progress.h"
#include "reports/report.h"

namespace {

nlohmann::json Fixture(const char* name) {
  std::string here = __FILE__;  // <repo>/bench/report_bench.cc (CMake passes absolute paths)
  here = here.substr(0, here.rfind('/'));
  std::ifstream file(here + "/../tests/reports/fixtures/" + name);
  std::stringstream s;
  s << file.rdbuf();
  return nlohmann::json::parse(s.str());
}

void BM_RenderHtmlCertify(benchmark::State& state) {
  const auto doc = Fixture("certify_e1_certified.json");
  for (auto _ : state) benchmark::DoNotOptimize(fbv::reports::RenderHtml(doc));
}
BENCHMARK(BM_RenderHtmlCertify);

void BM_RenderHtmlReproduce(benchmark::State& state) {
  const auto doc = Fixture("reproduce_endi.json");
  for (auto _ : state) benchmark::DoNotOptimize(fbv::reports::RenderHtml(doc));
}
BENCHMARK(BM_RenderHtmlReproduce);

void BM_RenderMarkdownCertify(benchmark::State& state) {
  const auto doc = Fixture("certify_e1_certified.json");
  for (auto _ : state) benchmark::DoNotOptimize(fbv::reports::RenderMarkdown(doc));
}
BENCHMARK(BM_RenderMarkdownCertify);

// What a worker pays per Advance() call: disabled (quiet / not a terminal), and enabled with
// the default 0.25 s rate limit (a clock read per call, a print at most 4 times a second).
void BM_ProgressAdvanceDisabled(benchmark::State& state) {
  fbv::bounds::Progress progress({.quiet = true});
  for (auto _ : state) progress.Advance();
}
BENCHMARK(BM_ProgressAdvanceDisabled)->Threads(1)->Threads(2);

void BM_ProgressAdvanceEnabled(benchmark::State& state) {
  static fbv::bounds::Progress progress({.force = true, .sink = [](std::string_view) {}});
  if (state.thread_index() == 0) progress.SetPhase("bench", 0, "items");
  for (auto _ : state) progress.Advance();
}
BENCHMARK(BM_ProgressAdvanceEnabled)->Threads(1)->Threads(2);

}  // namespace

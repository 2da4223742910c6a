// `bounds-check reproduce [--setup NAME] [--initial random|fixed] [--x0 "x1,..."] [--T T]
//  [--metric-mean M] [--metric-time T] [--noise ball|sphere] [--fit] [--json FILE] [--report FILE]`:
// the seed's case-study grid (3 methods x delta in {0.5, 0.25} x ebar, qbar in {0, 0.01, 0.1, 1} x
// 20 runs) under a named setup (docs/reproduction.md), with Tables 2-4 beside the seed's and its
// qualitative claims checked on both; --fit ranks every candidate setup by its distance to the paper.
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <algorithm>
#include <sstream>
#include <string>
#include <thread>

#include "bounds/errors.h"
#include "bounds/progress.h"
#include "cli/command.h"
#include "cli/output.h"
#include "clf/registry.h"
#include "reports/report.h"
#include "reports/verify_json.h"
#include "verify/reproduce.h"

namespace fbv::cli {
namespace {

struct ReproduceCliOptions {
  verify::ReproduceOptions repro;
  std::string setup = "documented";
  // Overrides of the setup (empty / <= 0: keep the setup's).
  std::string initial, x0, metric_mean, metric_time, noise;
  double T = 0;
  bool fit = false;
  std::string json_path, report_path;
  bool quiet = false;
};

/// The named setup with the command line's overrides; renamed "custom" when any applies.
verify::ReproduceSetup ResolveSetup(const ReproduceCliOptions& o, int n) {
  verify::ReproduceSetup s = verify::SetupByName(o.setup);
  const verify::ReproduceSetup named = s;
  if (!o.initial.empty()) s.initial = verify::ParseInitialKind(o.initial);
  if (!o.x0.empty()) {
    if (!o.initial.empty() && s.initial != verify::InitialKind::kFixed)
      throw bounds::UsageError("--x0 gives one initial state for every run: it needs --initial fixed");
    s.x0 = verify::ParseState(o.x0, n, "--x0");
    s.initial = verify::InitialKind::kFixed;
  }
  if (o.T != 0) {
    if (!(o.T > 0)) throw bounds::UsageError("--T must be positive");
    s.T = o.T;
  }
  if (!o.metric_mean.empty()) s.metric.mean = verify::ParseMetricMean(o.metric_mean);
  if (!o.metric_time.empty()) s.metric.time = verify::ParseMetricTime(o.metric_time);
  if (!o.noise.empty()) {
    if (o.noise != "ball" && o.noise != "sphere")
      throw bounds::UsageError("--noise must be ball or sphere, not '" + o.noise + "'");
    s.noise_on_sphere = o.noise == "sphere";
  }
  if (verify::CanonicalSetupName(s) != verify::CanonicalSetupName(named) || s.x0.size() > 0) {
    s.name = "custom";
    s.description = "setup '" + named.name + "' with command-line overrides: " +
                    verify::CanonicalSetupName(s) + (s.x0.size() > 0 ? " from --x0" : "");
  }
  return s;
}

void PrintTables(std::ostream& out, const verify::ReproduceResult& r) {
  out << std::fixed << std::setprecision(4);
  out << "setup " << r.setup.name << " (" << verify::CanonicalSetupName(r.setup) << "): "
      << r.setup.description << "\n";
  out << "Tables 3/4: M and D, ours (paper)\n";
  out << "method delta  ebar   qbar  |  M ours  (paper)  |  D ours  (paper)\n";
  for (const auto& c : r.cells) {
    out << std::setw(6) << verify::MethodName(c.method) << " " << std::setw(5) << c.delta << " "
        << std::setw(5) << c.ebar << " " << std::setw(6) << c.qbar << "  | " << std::setw(8) << c.M
        << " (" << std::setw(7) << c.paper_M << ") | " << std::setw(8) << c.D << " ("
        << std::setw(7) << c.paper_D << ")\n";
  }
  out << "\nTable 2: compute time per initial value [s], ours (paper, speed-up)\n";
  for (const auto& t : r.table2)
    out << std::setw(6) << verify::MethodName(t.method) << " delta " << t.delta << ": "
        << std::setprecision(5) << t.seconds_per_run << " (" << std::setprecision(1)
        << t.paper_seconds << ", " << std::setprecision(0) << t.speedup << "x)\n"
        << std::setprecision(4);
  out << "\nClaims of the seed (cells where the claim holds: ours / paper / cells)\n";
  for (const auto& c : r.claims)
    out << "  " << c.id << ": " << c.ours_count << " / " << c.paper_count << " / " << c.of
        << (c.ours_holds ? "  holds here" : "  does not hold here") << "\n";
  out << "\nwall time " << std::setprecision(2) << r.wall_seconds << " s on " << r.threads
      << " threads\n";
}

void PrintFit(std::ostream& out, const reports::ReproduceFitReport& fit) {
  out << "\nFit of the candidate setups to the paper's Tables 3/4 (best first; median relative "
         "error over the cells; claims holding in every cell)\n";
  out << "setup                                     err M    err D   claims  diverged runs\n";
  const std::size_t shown = fit.fits.size();
  for (std::size_t i = 0; i < shown; ++i) {
    const verify::SetupFit& f = fit.fits[i];
    out << std::left << std::setw(40) << verify::CanonicalSetupName(f.setup) << std::right
        << std::setprecision(3) << std::setw(8) << f.median_rel_error_M << " " << std::setw(8)
        << f.median_rel_error_D << "   " << f.claims_holding << "/" << f.claims << "     "
        << f.diverged_runs << "\n";
  }
  if (shown < fit.fits.size()) out << "(" << fit.fits.size() - shown << " more in the JSON)\n";
  out << std::setprecision(4);
}

int RunReproduce(ReproduceCliOptions o) {
  CheckOutputPaths("--json", o.json_path, "--report", o.report_path);
  if (o.repro.threads <= 0) o.repro.threads = std::max(1u, std::thread::hardware_concurrency());
  o.repro.setup = ResolveSetup(o, clf::MakeProblem(o.repro.problem)->n());
  const auto start = std::chrono::steady_clock::now();
  // Progress on stderr (runs done of cells x runs, cells done, ETA): terminal only, not --quiet.
  bounds::Progress progress({.quiet = o.quiet});
  o.repro.progress = &progress;
  const verify::ReproduceResult result = verify::Reproduce(o.repro);
  progress.Finish();
  o.repro.progress = nullptr;
  std::optional<reports::ReproduceFitReport> fit;
  if (o.fit) {
    verify::FitOptions fo;
    fo.base = o.repro;
    fit.emplace();
    fit->fits = verify::FitSetups(fo);
    verify::ReproduceOptions best = o.repro;
    best.setup = fit->fits.front().setup;
    fit->best = verify::Reproduce(best);
  }
  reports::Provenance pv;
  pv.command_line = FullCommandLine();
  pv.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::json doc = reports::ReproduceToJson(o.repro, result, pv, fit ? &*fit : nullptr);
  if (!o.json_path.empty()) reports::WriteJsonTo(doc, o.json_path);
  if (!o.report_path.empty()) reports::WriteReportFiles(doc, o.report_path);
  std::ostream& out = o.json_path == "-" ? std::cerr : std::cout;
  if (!o.quiet) PrintTables(out, result);
  if (!o.quiet && fit) PrintFit(out, *fit);
  return kExitCertified;  // no verdict
}

const bool kRegistered = Register([](CLI::App& root, Dispatch& dispatch) {
  auto o = std::make_shared<ReproduceCliOptions>();
  o->repro.threads = 0;
  auto* sub = root.add_subcommand("reproduce", "Reproduce the seed's case study (Tables 2-4)");
  sub->add_option("--problem", o->repro.problem, "problem (default endi)");
  sub->add_option("--setup", o->setup,
                  "named setup: documented (default) | paper-state | fitted, or "
                  "INITIAL/T<T>/MEAN/TIME/NOISE (docs/reproduction.md)");
  sub->add_option("--initial", o->initial, "random | fixed: overrides the setup's initial states");
  sub->add_option("--x0", o->x0, "\"x1,...,xn\": every run from this state (implies --initial fixed)");
  sub->add_option("--T", o->T, "horizon: overrides the setup's (documented: 20; at most 1e7 sampling steps)")->check(PositiveNumber());
  sub->add_option("--metric-mean", o->metric_mean, "norm-of-mean | mean-of-norms: overrides the setup's");
  sub->add_option("--metric-time", o->metric_time, "final | time-average: overrides the setup's");
  sub->add_option("--noise", o->noise, "ball | sphere: overrides the setup's noise model");
  sub->add_flag("--fit", o->fit, "also rank every candidate setup by its distance to the paper");
  sub->add_option("--runs", o->repro.runs, "initial states per cell (default 20)")->check(IntegerBetween(1, kMaxIntOption));
  sub->add_option("--seed", o->repro.seed, "seed of initial states and noise (default 1)")->check(UnsignedInteger());
  AddThreadsOption(sub, &o->repro.threads, "default: all cores");
  sub->add_option("--json", o->json_path, "write the result JSON to FILE ('-' for stdout)");
  sub->add_option("--report", o->report_path, "write an HTML report (and .md) to FILE");
  sub->add_flag("-q,--quiet", o->quiet, "no tables, no progress");
  dispatch.OnSubcommand(sub, [o] { return RunReproduce(*o); });
});

}  // namespace
}  // namespace fbv::cli

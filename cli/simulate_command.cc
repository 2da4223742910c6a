// `bounds-check simulate --method M --problem P --delta D --ebar E --qbar Q --runs N --T T
//  --seed K [--json FILE] [--report FILE.html]`: sample-and-hold closed-loop simulation under
// measurement error and disturbance (docs/theory.md 6.3); prints M, D and the time per run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "bounds/errors.h"
#include "bounds/progress.h"
#include "cli/command.h"
#include "cli/output.h"
#include "clf/registry.h"
#include "reports/report.h"
#include "reports/verify_json.h"
#include "verify/simulate.h"
#include "verify/table_controller.h"

namespace fbv::cli {
namespace {

struct SimulateCliOptions {
  std::string method = "obc";
  std::string problem = "endi";
  double delta = 0.25, ebar = 0, qbar = 0, T = 20, S = 0, r = 0.1, alpha = 0.1;
  int runs = 20;
  int threads = 2;
  std::uint64_t seed = 1;
  std::string solver = "structured";
  std::string noise = "ball";
  std::string integrator = "auto";
  std::string initial = "random";
  std::string x0;  ///< "x1,...,xn"; implies --initial fixed
  std::string metric_mean = "norm-of-mean", metric_time = "final";
  std::string json_path, report_path;
  std::string controller_path;  ///< certified input table (verify/table_controller.h)
  bool quiet = false;
  bool initial_given = false;
};

int RunSimulate(const SimulateCliOptions& o) {
  CheckOutputPaths("--json", o.json_path, "--report", o.report_path);
  verify::CheckSimulationHorizon(o.T, o.delta);
  const auto problem = clf::MakeProblem(o.problem);
  verify::SimulationOptions so;
  so.method = verify::ParseMethod(o.method);
  so.controller.delta = o.delta;
  so.controller.r = o.r;
  so.controller.alpha = o.alpha;
  if (o.solver == "structured") so.controller.path = verify::SolverPath::kStructured;
  else if (o.solver == "ipopt") so.controller.path = verify::SolverPath::kGeneral;
  else throw bounds::UsageError("--solver must be structured or ipopt, not '" + o.solver + "'");
  if (o.noise != "ball" && o.noise != "sphere")
    throw bounds::UsageError("--noise must be ball or sphere, not '" + o.noise + "'");
  so.noise_on_sphere = o.noise == "sphere";
  if (o.integrator == "auto") so.integrator = verify::Integrator::kAuto;
  else if (o.integrator == "exact") so.integrator = verify::Integrator::kExact;
  else if (o.integrator == "odeint") so.integrator = verify::Integrator::kOdeint;
  else throw bounds::UsageError("--integrator must be auto, exact or odeint");
  so.ebar = o.ebar, so.qbar = o.qbar, so.T = o.T, so.runs = o.runs, so.seed = o.seed;
  so.S = o.S > 0 ? o.S : problem->defaults().S;
  so.threads = o.threads;
  so.metric = {verify::ParseMetricMean(o.metric_mean), verify::ParseMetricTime(o.metric_time)};
  std::shared_ptr<const bounds::local::InputTable> table;
  if (!o.controller_path.empty()) {
    table = std::make_shared<bounds::local::InputTable>(verify::ReadInputTable(o.controller_path));
    if (table->n != problem->n() || table->m != problem->m())
      throw bounds::UsageError("--controller: the table's dimensions do not match problem '" + problem->name() + "'");
    if (std::abs(table->delta - o.delta) > 1e-12 * table->delta)
      std::cerr << "note: the table was certified for delta = " << table->delta << ", simulating delta = "
                << o.delta << "\n";
    so.make_controller = [table] { return std::make_unique<verify::TableController>(*table); };
  }
  if (o.initial != "random" && o.initial != "fixed")
    throw bounds::UsageError("--initial must be random or fixed, not '" + o.initial + "'");
  if (!o.x0.empty() && o.initial_given && o.initial == "random")
    throw bounds::UsageError("--x0 gives one initial state for every run: it needs --initial fixed");
  if (!o.x0.empty() || o.initial == "fixed") {
    verify::Vec x0;
    if (!o.x0.empty()) {
      x0 = verify::ParseState(o.x0, problem->n(), "--x0");
    } else if (const auto paper = verify::PaperInitialState(*problem)) {
      x0 = *paper;
    } else {
      throw bounds::UsageError("--initial fixed needs --x0 for problem '" + problem->name() +
                               "' (no paper state)");
    }
    so.initial_states.assign(static_cast<std::size_t>(std::max(1, so.runs)), x0);
  }
  bounds::Progress progress({.quiet = o.quiet});
  progress.SetPhase("simulate", static_cast<std::uint64_t>(std::max(0, so.runs)), "runs");
  so.progress = &progress;
  const auto t0 = std::chrono::steady_clock::now();
  const verify::SimulationResult result = verify::Simulate(*problem, so);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.Finish();
  reports::Provenance pv;
  pv.command_line = FullCommandLine();
  pv.phases.emplace_back("simulate", seconds);
  pv.wall_seconds = seconds;
  so.progress = nullptr;
  const nlohmann::json doc = reports::SimulateToJson(problem->name(), so, result, pv);
  if (!o.json_path.empty()) reports::WriteJsonTo(doc, o.json_path);
  if (!o.report_path.empty()) reports::WriteReportFiles(doc, o.report_path);
  if (o.json_path != "-" && !o.quiet) {
    std::cout << "simulate " << verify::MethodName(so.method) << " on " << problem->name()
              << ": delta " << o.delta << ", ebar " << o.ebar << ", qbar " << o.qbar << ", "
              << so.runs << " runs of T = " << o.T << " (" << result.integrator << ")\n"
              << "  M = " << result.M << "  D = " << result.D << "  seconds per run = "
              << result.seconds_per_run << "\n";
  }
  return kExitCertified;  // no verdict: a simulation certifies nothing
}

const bool kRegistered = Register([](CLI::App& root, Dispatch& dispatch) {
  auto o = std::make_shared<SimulateCliOptions>();
  auto* sub = root.add_subcommand("simulate", "Sample-and-hold simulation under ME and SD (docs/theory.md 6)");
  sub->add_option("--method", o->method, "dia | obc | infc (default obc)");
  sub->add_option("--problem", o->problem, "built-in name or problem file (default endi)");
  sub->add_option("--delta", o->delta, "sampling period (default 0.25)")->check(PositiveNumber());
  sub->add_option("--ebar", o->ebar, "measurement-error bound (default 0)")->check(NonNegativeNumber());
  sub->add_option("--qbar", o->qbar, "disturbance bound (default 0)")->check(NonNegativeNumber());
  sub->add_option("--runs", o->runs, "number of initial states (default 20)")->check(IntegerBetween(1, kMaxIntOption));
  sub->add_option("--T", o->T, "horizon (default 20; at most 1e7 sampling steps)")->check(PositiveNumber());
  sub->add_option("--seed", o->seed, "seed of initial states and noise (default 1)")->check(UnsignedInteger());
  sub->add_option("--S", o->S, "norm of the initial states (default: the problem's S)")->check(PositiveNumber());
  sub->add_option("--r", o->r, "DiA aiming radius (default 0.1)")->check(PositiveNumber());
  sub->add_option("--alpha", o->alpha, "InfC parameter (default 0.1)")->check(PositiveNumber());
  sub->add_option("--solver", o->solver, "structured | ipopt (default structured)");
  sub->add_option("--noise", o->noise, "ball | sphere: where e_k, q_k are drawn (default ball)");
  sub->add_option("--integrator", o->integrator, "auto | exact | odeint (default auto)");
  sub->add_option("--initial", o->initial,
                  "random | fixed: runs from seeded states of norm S, or all from one state "
                  "(--x0, else the paper's) (default random)")
      ->each([o](const std::string&) { o->initial_given = true; });
  sub->add_option("--x0", o->x0, "\"x1,...,xn\": every run from this state (implies --initial fixed)");
  sub->add_option("--metric-mean", o->metric_mean,
                  "norm-of-mean | mean-of-norms: M = |mean x| or mean |x| (default norm-of-mean)");
  sub->add_option("--metric-time", o->metric_time,
                  "final | time-average: M, D at T or averaged over the samples (default final)");
  sub->add_option("--threads", o->threads, "parallel runs (default 2; 1 with ipopt)")
      ->check(IntegerBetween(1, kMaxThreads));
  sub->add_option("--controller", o->controller_path,
                  "certified input table FILE (the local construction's JSON) as the feedback");
  sub->add_option("--json", o->json_path, "write the result JSON to FILE ('-' for stdout)");
  sub->add_option("--report", o->report_path, "write an HTML report (and .md) to FILE");
  sub->add_flag("-q,--quiet", o->quiet, "no summary on stdout, no progress on stderr");
  dispatch.OnSubcommand(sub, [o] { return RunSimulate(*o); });
});

}  // namespace
}  // namespace fbv::cli

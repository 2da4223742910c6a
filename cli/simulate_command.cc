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
#include "verify/empirical_limit.h"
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
  bool noise_given = false;
  double s = 0;                 ///< target radius of the B_s count (default: the problem's s)
  std::string find_limit;       ///< "" | "delta" | "ebar"
  double limit_lo = 0, limit_hi = 0, limit_tol = 1e-3;
};

/// `--find-limit delta|ebar`: the empirical limit (verify/empirical_limit.h), printed with its
/// evidence; --json writes {"empirical": {...}, "evaluations": [...]}.
int RunFindLimit(const SimulateCliOptions& o, const bounds::Problem& problem,
                 const verify::SimulationOptions& so) {
  verify::EmpiricalLimitOptions lo;
  lo.parameter = verify::ParseLimitParameter(o.find_limit);
  lo.simulation = so;
  lo.simulation.progress = nullptr;
  lo.s = o.s;
  lo.lo = o.limit_lo, lo.hi = o.limit_hi, lo.rel_tol = o.limit_tol;
  const verify::EmpiricalLimit r = verify::FindEmpiricalLimit(problem, lo);
  const std::string name = verify::LimitParameterName(r.parameter);
  if (!o.json_path.empty()) {
    verify::EmpiricalSummary sum;
    verify::AddToSummary(r, &sum);
    const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    nlohmann::json evals = nlohmann::json::array();
    for (const auto& e : r.evaluations)
      evals.push_back({{name, e.value}, {"reached", e.reached}, {"runs", e.runs}, {"diverged", e.diverged},
                       {"max_final_norm", num(e.max_final_norm)}});
    nlohmann::json doc = {
        {"kind", "empirical-limit"}, {"problem", problem.name()}, {"method", r.method},
        {"empirical", {{"delta_limit", num(sum.delta_limit)}, {"ebar_limit", num(sum.ebar_limit)},
                       {"runs", sum.runs}, {"seed", sum.seed}, {"noise", sum.noise}}},
        {"parameter", name}, {"limit", r.limit}, {"failing", num(r.failing)}, {"bracketed", r.bracketed},
        {"lo_fails", r.lo_fails}, {"delta", r.fixed_delta}, {"ebar", r.fixed_ebar}, {"qbar", r.qbar},
        {"S", r.S}, {"s", r.s}, {"T", r.T}, {"seconds", r.seconds}, {"evaluations", evals}};
    if (r.parameter == verify::LimitParameter::kDelta) doc["empirical"]["delta_is_lower_bound"] = sum.delta_is_lower_bound;
    else doc["empirical"]["ebar_is_lower_bound"] = sum.ebar_is_lower_bound;
    reports::WriteJsonTo(doc, o.json_path);
  }
  if (o.json_path != "-" && !o.quiet) {
    std::cout << "empirical " << name << " limit of " << r.method << " on " << problem.name() << " ("
              << r.noise << " noise, " << r.runs << " runs from |x0| = " << r.S << ", T = " << r.T
              << ", target B_s with s = " << r.s << ", seed " << r.seed << ")\n  ";
    if (r.parameter == verify::LimitParameter::kDelta) std::cout << "ebar " << r.fixed_ebar;
    else std::cout << "delta " << r.fixed_delta;
    std::cout << ", qbar " << r.qbar << ": ";
    if (r.lo_fails)
      std::cout << "runs fail already at " << name << " = " << r.failing << "\n";
    else if (!r.bracketed)
      std::cout << name << " limit >= " << r.limit << " (every run reached B_s up to the end of the scan)\n";
    else
      std::cout << name << " limit = " << r.limit << " (all runs reach B_s; at " << r.failing
                << " some do not)\n";
    for (const auto& e : r.evaluations) {
      if (e.value != r.limit && e.value != r.failing) continue;
      std::cout << "  at " << name << " = " << e.value << ": " << e.reached << "/" << e.runs
                << " runs reached B_s, " << e.diverged << " diverged, max final |x| = " << e.max_final_norm
                << (e.first_failing_run >= 0 ? ", first failing run " + std::to_string(e.first_failing_run) : "")
                << "\n";
    }
    std::cout << "  " << r.evaluations.size() << " evaluations in " << r.seconds << " s\n";
    std::cout << "  a simulation refutes, never certifies: a certified " << name
              << " above this limit would be a bug\n";
  }
  return kExitCertified;
}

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
  if (o.noise != "ball" && o.noise != "sphere" && o.noise != "worst-case")
    throw bounds::UsageError("--noise must be ball, sphere or worst-case, not '" + o.noise + "'");
  so.noise_on_sphere = o.noise == "sphere";
  so.worst_case_noise = o.noise == "worst-case";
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
  if (!o.find_limit.empty()) {
    if (!o.report_path.empty()) throw bounds::UsageError("--find-limit writes no --report (use --json)");
    if (o.noise == "ball" && !o.noise_given) so.worst_case_noise = true;  // the limit's default noise
    return RunFindLimit(o, *problem, so);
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
    const double s = o.s > 0 ? o.s : problem->defaults().s;
    const verify::TargetReach reach = verify::CountTargetReach(result, s);
    std::cout << "  reached B_s (s = " << s << ", every sample of the last quarter of T): " << reach.reached
              << "/" << reach.runs << " runs; diverged " << reach.diverged << "; max final |x| = "
              << reach.max_final_norm << "\n";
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
  sub->add_option("--noise", o->noise,
                  "ball | sphere | worst-case: e_k, q_k drawn in the ball, on the sphere, or chosen against "
                  "the decay (default ball; worst-case with --find-limit)")
      ->each([o](const std::string&) { o->noise_given = true; });
  sub->add_option("--s", o->s, "target radius of the B_s count (default: the problem's s)")->check(PositiveNumber());
  sub->add_option("--find-limit", o->find_limit,
                  "delta | ebar: search the largest delta (at --ebar) or ebar (at --delta) at which every "
                  "run reaches B_s (the empirical limit)");
  sub->add_option("--limit-lo", o->limit_lo, "start of the limit scan (default T/1000 or s/100)")->check(PositiveNumber());
  sub->add_option("--limit-hi", o->limit_hi, "end of the limit scan (default T/4 or s)")->check(PositiveNumber());
  sub->add_option("--limit-tol", o->limit_tol, "relative bisection tolerance of the limit (default 1e-3)")
      ->check(PositiveNumber());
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

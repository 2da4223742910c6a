// `bounds-check verify --method M --problem P --samples N [--json FILE] [--report FILE.html]`:
// the decay inequalities of docs/theory.md section 4 on sampled states, as printed in the seed
// ("paper") and as provable. Sampling certifies nothing, but a violated provable row whose
// hypotheses hold contradicts a lemma: exit 1 then, 0 otherwise (64/65 for bad input). The last
// line on stdout is a one-line summary.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "bounds/errors.h"
#include "bounds/progress.h"
#include "bounds/quantities.h"
#include "cli/command.h"
#include "cli/output.h"
#include "clf/registry.h"
#include "reports/report.h"
#include "reports/verify_json.h"
#include "verify/constants.h"
#include "verify/lemma_checks.h"

namespace fbv::cli {
namespace {

struct VerifyCliOptions {
  std::string method = "obc";
  std::string problem = "endi";
  int samples = 1000;
  double delta = 0, r = 0, alpha = 0, ebar = 0, qbar = 0, S = 0, s = 0, chi = -1;
  std::uint64_t seed = 1;
  std::string solver = "structured";
  std::string constants = "auto";
  double budget_seconds = 10;
  std::string json_path, report_path;
  bool quiet = false;
};

/// Constants from the certified branch and bound (bounds/quantities.h); nullopt if any is not ok.
std::optional<verify::LemmaConstants> CertifiedConstants(const bounds::Problem& p, double S, double s,
                                                         double rho_m, double ebar, double budget,
                                                         bounds::Progress* progress) {
  bounds::QuantityOptions qo;
  qo.S = bounds::Interval(S);
  qo.s = bounds::Interval(s);
  qo.ehat = bounds::Interval(s / 8);
  qo.qhat = bounds::Interval(s / 8);
  qo.margin = rho_m;
  qo.budget_seconds = budget;
  qo.progress = progress;
  const bounds::Quantities q = bounds::ComputeQuantities(p, qo);
  for (const bounds::Quantity* x : q.All())
    if (!x->ok()) return std::nullopt;
  verify::LemmaConstants c;
  c.S = S, c.s = s, c.ehat = s / 8, c.qhat = s / 8;
  c.Lhat = q.Lhat.rigorous(), c.Sstar = q.Sstar.rigorous(), c.Lhatstar = q.Lhatstar.rigorous();
  c.LipL = q.LipL.rigorous(), c.Lipf = q.Lipf.rigorous(), c.Mtilde = q.Mtilde.rigorous();
  c.shat = q.shat.rigorous(), c.lhat = q.lhat.rigorous(), c.sstar = q.sstar.rigorous();
  c.wbar = q.wbar.rigorous(), c.Rc = q.Rc;
  // Not among the certified quantities: sup of L over B_{Sstar + ebar}, sampled.
  c.Lhatstar_e = verify::EstimateConstants(p, S, s, s / 8, s / 8, rho_m, ebar, 2000, 7).Lhatstar_e;
  c.Lhatstar_e = std::max(c.Lhatstar_e, c.Lhatstar);
  c.certified = true;
  c.source = "bounds::ComputeQuantities (certified enclosures, rigorous sides; Lhatstar_e sampled)";
  return c;
}

/// "verify obc on endi: no violation in the 7 provable rows with hypotheses met (...)".
std::string SummaryLine(const std::string& method, const std::string& problem,
                        const verify::LemmaCheckReport& report, int exit_code) {
  int provable_met = 0, provable_met_violated = 0, provable_unmet_violated = 0, paper_violated = 0;
  for (const verify::CheckResult& c : report.checks) {
    if (c.version == "paper") {
      paper_violated += c.violations > 0;
    } else if (c.hypotheses_met) {
      ++provable_met;
      provable_met_violated += c.violations > 0;
    } else {
      provable_unmet_violated += c.violations > 0;
    }
  }
  std::string line = "verify " + method + " on " + problem + ": ";
  line += exit_code == 0 ? "NO VIOLATION in the " + std::to_string(provable_met) +
                               " provable rows with hypotheses met"
                         : "VIOLATED: " + std::to_string(provable_met_violated) + " of the " +
                               std::to_string(provable_met) +
                               " provable rows with hypotheses met have violations";
  line += " (paper rows violated: " + std::to_string(paper_violated) +
          ", provable rows with unmet hypotheses violated: " + std::to_string(provable_unmet_violated) +
          "; sampled, not certified); exit " + std::to_string(exit_code);
  return line;
}

int RunVerify(const VerifyCliOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  const auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  CheckOutputPaths("--json", o.json_path, "--report", o.report_path);
  const auto problem = clf::MakeProblem(o.problem);
  const bounds::ProblemDefaults d = problem->defaults();
  verify::LemmaCheckOptions lo;
  lo.method = verify::ParseMethod(o.method);
  lo.controller.delta = o.delta > 0 ? o.delta : d.delta;
  lo.controller.r = o.r > 0 ? o.r : d.r;
  lo.controller.alpha = o.alpha > 0 ? o.alpha : d.alpha;
  if (o.solver == "structured") lo.controller.path = verify::SolverPath::kStructured;
  else if (o.solver == "ipopt") lo.controller.path = verify::SolverPath::kGeneral;
  else throw bounds::UsageError("--solver must be structured or ipopt, not '" + o.solver + "'");
  if (o.samples < 3) throw bounds::UsageError("--samples must be at least 3");
  if (o.ebar < 0 || o.qbar < 0) throw bounds::UsageError("--ebar and --qbar must be >= 0");
  lo.ebar = o.ebar, lo.qbar = o.qbar, lo.samples = o.samples, lo.seed = o.seed, lo.chi = o.chi;
  const double S = o.S > 0 ? o.S : d.S, s = o.s > 0 ? o.s : d.s;
  if (!(s < S)) throw bounds::UsageError("--s must be smaller than --S");

  // The constants: the enlarged ball needs Mtilde and LipL, so iterate the margin twice.
  const auto t_constants = std::chrono::steady_clock::now();
  bounds::Progress progress({.quiet = o.quiet});
  std::optional<verify::LemmaConstants> k;
  const auto margin = [&](const verify::LemmaConstants& c) {
    return verify::EnlargementMargin(lo.controller.delta, c.Mtilde, o.ebar, o.qbar, lo.controller.r,
                                     lo.controller.alpha, c.LipL);
  };
  const bool theory = (o.constants == "auto" || o.constants == "theory");
  if (theory) {
    k = verify::TheoryExampleConstants(problem->name(), 1.0);
    for (int it = 0; k && it < 3; ++it) k = verify::TheoryExampleConstants(problem->name(), k->Sstar + margin(*k));
    if (!k && o.constants == "theory")
      throw bounds::UsageError("--constants theory: no docs/theory.md section 8 values for '" + problem->name() + "'");
  }
  if (!k && o.constants != "certified" && o.constants != "sampled" && o.constants != "auto")
    throw bounds::UsageError("--constants must be auto, theory, certified or sampled");
  verify::LemmaConstants est;
  if (!k) {
    est = verify::EstimateConstants(*problem, S, s, s / 8, s / 8, 0.5, o.ebar, 4000, o.seed);
    est = verify::EstimateConstants(*problem, S, s, s / 8, s / 8, margin(est), o.ebar, 4000, o.seed);
  }
  if (!k && (o.constants == "certified" || o.constants == "auto")) {
    try {
      k = CertifiedConstants(*problem, S, s, margin(est), o.ebar, o.budget_seconds, &progress);
      progress.Finish();
    } catch (const std::exception& e) {
      progress.Finish();
      if (o.constants == "certified") throw;
      if (!o.quiet) std::cerr << "bounds-check verify: certified constants failed (" << e.what() << ")\n";
    }
    if (!k && o.constants == "certified")
      throw bounds::UsageError("--constants certified: a quantity could not be enclosed within the budget");
    if (!k && !o.quiet)
      std::cerr << "bounds-check verify: certified constants unavailable; using sampled estimates\n";
  }
  if (!k) k = est;
  const double constants_seconds = since(t_constants);

  const verify::LemmaCheckReport report = verify::RunLemmaChecks(*problem, *k, lo);
  reports::Provenance pv;
  pv.command_line = FullCommandLine();
  pv.seeds["samples"] = o.seed;
  if (!k->certified) pv.seeds["sampled_constants"] = o.seed;
  pv.budgets["constants_budget_seconds"] = o.budget_seconds;
  pv.budgets["samples"] = o.samples;
  pv.phases.emplace_back("constants (" + o.constants + ")", constants_seconds);
  pv.phases.emplace_back("lemma checks", report.seconds);
  pv.wall_seconds = since(t_start);
  const nlohmann::json doc = reports::VerifyToJson(problem->name(), lo, report, pv);
  const int exit_code = reports::VerifyExitCode(report);
  if (!o.json_path.empty()) reports::WriteJsonTo(doc, o.json_path);
  if (!o.report_path.empty()) reports::WriteReportFiles(doc, o.report_path);
  if (!o.quiet) {
    std::ostream& out = o.json_path == "-" ? std::cerr : std::cout;
    out << "verify " << verify::MethodName(lo.method) << " on " << problem->name() << " (delta "
        << lo.controller.delta << ", ebar " << o.ebar << ", qbar " << o.qbar << "), constants: "
        << k->source << "\n";
    for (const auto& c : report.checks)
      out << "  " << std::left << std::setw(26) << c.name << std::setw(9) << c.version << std::right
          << " samples " << std::setw(6) << c.samples << "  violations " << std::setw(6)
          << c.violations << "  min slack " << std::setw(13) << c.min_slack
          << (c.hypotheses_met ? "" : "  [hypotheses unmet]") << "\n";
  }
  (o.json_path == "-" ? std::cerr : std::cout)
      << SummaryLine(verify::MethodName(lo.method), problem->name(), report, exit_code) << "\n";
  return exit_code;
}

const bool kRegistered = Register([](CLI::App& root, Dispatch& dispatch) {
  auto o = std::make_shared<VerifyCliOptions>();
  auto* sub = root.add_subcommand(
      "verify", "Check the decay lemmas (docs/theory.md 4) on sampled states. Exit 0: no provable row "
                "whose hypotheses hold has a violation; 1: one has (paper rows and rows with unmet "
                "hypotheses never change the exit code)");
  sub->add_option("--method", o->method, "dia | obc | infc (default obc)");
  sub->add_option("--problem", o->problem, "built-in name or problem file (default endi)");
  sub->add_option("--samples", o->samples, "states (a third each: annulus, spheres, adversarial; default 1000)")
      ->check(IntegerBetween(3, kMaxIntOption));
  sub->add_option("--delta", o->delta, "sampling period (default: the problem's)")->check(PositiveNumber());
  sub->add_option("--r", o->r, "DiA radius (default: the problem's)")->check(PositiveNumber());
  sub->add_option("--alpha", o->alpha, "InfC parameter (default: the problem's)")->check(PositiveNumber());
  sub->add_option("--ebar", o->ebar, "measurement error drawn in the ball (default 0)")->check(NonNegativeNumber());
  sub->add_option("--qbar", o->qbar, "disturbance drawn in the ball (default 0)")->check(NonNegativeNumber());
  sub->add_option("--chi", o->chi, "Thm 2 chi (default: the corrected bound)")->check(PositiveNumber());
  sub->add_option("--S", o->S, "starting radius (default: the problem's)")->check(PositiveNumber());
  sub->add_option("--s", o->s, "target radius (default: the problem's)")->check(PositiveNumber());
  sub->add_option("--seed", o->seed, "seed (default 1)")->check(UnsignedInteger());
  sub->add_option("--solver", o->solver, "structured | ipopt (default structured)");
  sub->add_option("--constants", o->constants,
                  "auto | theory | certified | sampled (default auto: docs/theory.md 8 for e1-e5, else certified, "
                  "else sampled estimates)");
  sub->add_option("--budget-seconds", o->budget_seconds, "budget of the certified constants (default 10)")
      ->check(PositiveNumber());
  sub->add_option("--json", o->json_path, "write the result JSON to FILE ('-' for stdout)");
  sub->add_option("--report", o->report_path, "write an HTML report (and .md) to FILE");
  sub->add_flag("-q,--quiet", o->quiet, "no table and no progress; only the summary line");
  dispatch.OnSubcommand(sub, [o] { return RunVerify(*o); });
});

}  // namespace
}  // namespace fbv::cli

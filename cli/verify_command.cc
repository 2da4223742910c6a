// `bounds-check verify --method M --problem P --samples N [--json FILE] [--report FILE.html]`:
// the decay inequalities of docs/theory.md section 4 on sampled states, as printed in the seed
// ("paper") and as provable. Sampling certifies nothing, but a violated provable row whose
// hypotheses hold contradicts a lemma: exit 1 then; 2 when no provable row could be checked;
// 0 otherwise (64/65 for bad input). The last line on stdout is a one-line summary.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "bounds/certify.h"
#include "bounds/errors.h"
#include "bounds/progress.h"
#include "cli/command.h"
#include "cli/output.h"
#include "clf/problem_file.h"
#include "clf/registry.h"
#include "reports/report.h"
#include "reports/verify_json.h"
#include "verify/constants_choice.h"
#include "verify/lemma_checks.h"

namespace fbv::cli {
namespace {

struct VerifyCliOptions {
  std::string method = "obc";
  std::string problem = "endi";
  int samples = 1000;
  double delta = 0, r = 0, alpha = 0, ebar = 0, qbar = 0, S = 0, s = 0, chi = -1;
  double margin = 0;          ///< used only when margin_given (else the main job's ehat + qhat)
  bool margin_given = false;
  std::uint64_t seed = 1;
  std::string solver = "structured";
  std::string constants = "auto";
  double budget_seconds = 10;
  std::string json_path, report_path;
  bool quiet = false;
  int threads = 0;  ///< --threads: 1 runs the certified constants on one core; 0 (default) or more, all cores
};

/// "verify obc on endi: NOTHING CHECKED: ..." / "NO VIOLATION in the 6 checked provable rows ..." /
/// "VIOLATED: ...", from the report's tally (the same counts as the document's summary).
std::string SummaryLine(const std::string& method, const std::string& problem,
                        const verify::LemmaCheckReport& report, int exit_code) {
  const verify::LemmaCheckTally t = verify::Tally(report);
  std::string line = "verify " + method + " on " + problem + ": ";
  if (exit_code == 1) {
    line += "VIOLATED: " + std::to_string(t.provable_violated) + " of the " +
            std::to_string(t.provable_held + t.provable_violated) + " checked provable rows have violations";
  } else if (exit_code == 2) {
    line += "NOTHING CHECKED: none of the " + std::to_string(t.provable) +
            " provable rows has its hypotheses met and an evaluated state (first: " +
            t.first_provable_not_checked + ")";
  } else {
    line += "NO VIOLATION in the " + std::to_string(t.provable_held) + " checked provable rows";
  }
  line += " (provable rows not checked: " + std::to_string(t.provable_not_checked) +
          "; paper rows violated: " + std::to_string(t.paper_with_violations) +
          ", provable rows with unmet hypotheses violated: " + std::to_string(t.provable_not_checked_with_violations) +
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
  if (!((o.s > 0 ? o.s : d.s) < (o.S > 0 ? o.S : d.S))) throw bounds::UsageError("--s must be smaller than --S");

  // The constants (verify/constants_choice.h).
  const auto t_constants = std::chrono::steady_clock::now();
  bounds::Progress progress({.quiet = o.quiet});
  verify::ConstantsRequest cr;
  cr.mode = o.constants;
  cr.method = lo.method;
  if (o.S > 0) cr.S = o.S;
  if (o.s > 0) cr.s = o.s;
  if (o.margin_given) cr.margin = o.margin;
  cr.ebar = o.ebar, cr.qbar = o.qbar;
  cr.controller = lo.controller;
  cr.seed = o.seed;
  cr.budget_seconds = o.budget_seconds;
  cr.progress = &progress;
  cr.parallel = o.threads != 1;
  if (const auto* fd = bounds::FindCapability<clf::FileDisturbanceDefaults>(*problem)) {
    cr.ehat = fd->default_ehat();
    cr.qhat = fd->default_qhat();
  }
  const verify::ChosenConstants chosen = verify::ChooseLemmaConstants(*problem, cr);
  progress.Finish();  // (the destructor clears the line when ChooseLemmaConstants throws)
  if (!o.quiet)
    for (const std::string& note : chosen.notes) std::cerr << "bounds-check verify: " << note << "\n";
  const std::optional<verify::LemmaConstants> k = chosen.constants;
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
    for (const auto& c : report.checks) {
      out << "  " << std::left << std::setw(26) << c.name << std::setw(9) << c.version << std::right
          << " samples " << std::setw(6) << c.samples << "  violations " << std::setw(6)
          << c.violations << "  min slack " << std::setw(13) << c.min_slack << "  "
          << (c.status == verify::CheckStatus::kHeld       ? "held"
              : c.status == verify::CheckStatus::kViolated ? "VIOLATED"
                                                           : "NOT CHECKED")
          << "\n";
      if (!c.status_reason.empty()) out << "      " << c.status_reason << "\n";
    }
  }
  (o.json_path == "-" ? std::cerr : std::cout)
      << SummaryLine(verify::MethodName(lo.method), problem->name(), report, exit_code) << "\n";
  return exit_code;
}

const bool kRegistered = Register([](CLI::App& root, Dispatch& dispatch) {
  auto o = std::make_shared<VerifyCliOptions>();
  auto* sub = root.add_subcommand(
      "verify", "Check the decay lemmas (docs/theory.md 4) on sampled states. Exit 0: no violation in the "
                "provable rows checked; 1: a provable row whose hypotheses hold has a violation; 2: no "
                "provable row was checked (hypotheses unmet or no state evaluated). Paper rows and rows "
                "not checked never make it 0 or 1");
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
  sub->add_option("--margin", o->margin, "Rc = Sstar + margin, as the main job's --margin (default ehat + qhat)")
      ->check(NonNegativeNumber())
      ->each([o](const std::string&) { o->margin_given = true; });
  sub->add_option("--seed", o->seed, "seed (default 1)")->check(UnsignedInteger());
  sub->add_option("--solver", o->solver, "structured | ipopt (default structured)");
  sub->add_option("--constants", o->constants,
                  "auto | theory | certified | sampled (default auto: docs/theory.md 8 for e1-e5 at S = 1, "
                  "s = 0.4, else the main job's certified quantities, else sampled estimates; the last two "
                  "on the main job's balls)");
  sub->add_option("--budget-seconds", o->budget_seconds, "budget of the certified constants (default 10)")
      ->check(PositiveNumber());
  sub->add_option("--json", o->json_path, "write the result JSON to FILE ('-' for stdout)");
  sub->add_option("--report", o->report_path, "write an HTML report (and .md) to FILE");
  sub->add_flag("-q,--quiet", o->quiet, "no table and no progress; only the summary line");
  AddThreadsOption(sub, &o->threads, "1: the certified constants on one core; default: all cores");
  dispatch.OnSubcommand(sub, [o] { return RunVerify(*o); });
});

}  // namespace
}  // namespace fbv::cli

// The main job: `bounds-check --method obc|dia|infc --problem NAME ...` (root options).
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>

#include "bounds/certify.h"
#include "bounds/constructions/registry.h"
#include "bounds/errors.h"
#include "bounds/float_io.h"
#include "bounds/progress.h"
#include "clf/registry.h"
#include "cli/command.h"
#include "cli/output.h"
#include "reports/certification_json.h"
#include "reports/report.h"
#include "reports/verify_json.h"

namespace fbv::cli {

namespace {

/// Parsed root options (strings for the decimals, so that 0.1 is enclosed, not rounded).
struct CheckOptions {
  std::string method = "obc";
  std::string construction = "paper";
  std::string problem;
  std::string S, s, ehat, qhat, delta, r, alpha, margin;
  double tol = 1e-3;
  double budget_seconds = 8.0;
  double find_S_budget_seconds = 240.0;
  long max_boxes = 0;
  /// Which of the budget options were given (--max-boxes alone switches the clock off).
  bool max_boxes_given = false, budget_seconds_given = false, find_S_budget_given = false;
  std::string json_path, report_path;
  bool quiet = false;
  bool find_S = false;
  bool serial = false;
  std::string command_line;
};

std::optional<bounds::Interval> ParseDecimal(const std::string& name, const std::string& text) {
  if (text.empty()) return std::nullopt;
  auto v = bounds::ParseEnclosure(text);
  if (!v || !bounds::IsFinite(*v))
    throw bounds::UsageError("--" + name + ": expected a finite decimal number, got '" + text + "'");
  return v;
}

std::string I6(const bounds::Interval& x) { return bounds::FormatInterval(x, 6); }

std::string Point(const bounds::Vec& x) {
  std::string s = "(";
  for (int i = 0; i < x.size(); ++i) s += (i ? ", " : "") + bounds::FormatExact(x[i]);
  return s + ")";
}

/// "obc", "dia", "infc" (bounds/method.h): the values of --method.
std::vector<std::string> MethodNames() {
  std::vector<std::string> names;
  for (bounds::Method m : bounds::kAllMethods) names.push_back(bounds::ToString(m));
  return names;
}

/// "paper | sublevel | local": the registered constructions.
std::string ConstructionIds() {
  std::string ids;
  for (const bounds::Construction* c : bounds::Constructions()) ids += (ids.empty() ? "" : " | ") + c->id();
  return ids;
}

/// An interval's lower end (certified values: admissible below it), "-" when absent.
std::string Down(const bounds::Interval& x) {
  return bounds::IsEmpty(x) ? std::string("-") : bounds::FormatDown(x.lower(), 6);
}

/// The region of a claim in one cell: "B_S -> B_s" or "{L <= c} -> {L <= ell}" as far as known.
std::string RegionText(const bounds::ClaimRegion& g) {
  std::string out = bounds::IsEmpty(g.S) ? "?" : "|x| <= " + bounds::FormatDown(g.S.lower(), 6);
  if (g.c && !bounds::IsEmpty(*g.c)) out += " (L <= " + bounds::FormatUp(g.c->upper(), 6) + ")";
  out += " -> ";
  out += bounds::IsEmpty(g.s) ? "?" : "|x| <= " + bounds::FormatUp(g.s.upper(), 6);
  if (g.ell && !bounds::IsEmpty(*g.ell)) out += " (L <= " + bounds::FormatUp(g.ell->upper(), 6) + ")";
  return out;
}

/// One row per construction run, side by side; the deciding one marked with '*'.
void PrintConstructions(std::ostream& out, const bounds::CertifyResult& r) {
  if (r.certificates.empty()) return;
  const auto pad = [](std::string s, std::size_t w) { return s.size() < w ? s + std::string(w - s.size(), ' ') : s + " "; };
  out << "\nconstructions (--construction " << r.construction << "; * decides the verdict)\n";
  out << "  " << pad("construction", 14) << pad("verdict", 14) << pad("delta", 13) << pad("ebar", 13)
      << pad("qbar", 13) << "region\n";
  for (int i = 0; i < static_cast<int>(r.certificates.size()); ++i) {
    const bounds::ConstructionResult& c = r.certificates[i];
    out << (i == r.chosen ? "* " : "  ") << pad(c.construction, 14) << pad(bounds::ToString(c.certificate.verdict), 14)
        << pad(Down(c.delta), 13) << pad(Down(c.ebar), 13) << pad(Down(c.qbar), 13) << RegionText(c.region)
        << (c.certificate.reason.empty() ? "" : "  (" + c.certificate.reason + ")") << "\n";
  }
}

void PrintResult(std::ostream& out, const bounds::CertifyResult& r) {
  using bounds::FormatDown;
  using bounds::FormatUp;
  out << "problem " << r.problem_name << " (n = " << r.n << ", m = " << r.m << "), method " << bounds::ToString(r.method) << "\n";
  out << "  S = " << I6(r.S) << ", s = " << I6(r.s) << ", ehat = " << I6(r.ehat) << ", qhat = " << I6(r.qhat)
      << "\n  delta = " << I6(r.delta) << " (" << r.delta_source << "), r = " << I6(r.r) << ", alpha = " << I6(r.alpha)
      << "\n  constants ball Rc = " << FormatUp(r.quantities.Rc, 6) << ", Sstar shell width " << FormatUp(r.quantities.shell, 6)
      << "\n\nquantities (enclosure; the certificate uses the marked end)\n";
  const auto line = [&](const bounds::Quantity& q) {
    std::string side = bounds::ToString(q.side);
    out << "  " << q.name << std::string(q.name.size() < 9 ? 9 - q.name.size() : 1, ' ') << I6(q.enclosure)
        << "  " << side << (q.ok() ? "" : "  NOT FINITE")
        << (q.informational ? "  (informational: not used by the certificate)" : "") << "  [" << q.stop
        << (q.stopped_by == bounds::BudgetStop::kNotRun ? "" : ", stopped by " + bounds::ToString(q.stopped_by))
        << ", " << q.boxes << " boxes, " << FormatUp(q.seconds, 3) << " s]\n";
  };
  for (const bounds::Quantity* q : r.quantities.All()) line(*q);
  if (r.euler_decay) line(*r.euler_decay);
  out << "  budget: " << (r.max_boxes ? std::to_string(*r.max_boxes) : "default") << " boxes per search, "
      << (std::isfinite(r.budget_seconds) ? FormatUp(r.budget_seconds, 3) + " s" : std::string("no clock")) << "; "
      << (r.reproducible() ? "no search was stopped by the clock (reproducible)"
                           : "the clock stopped some searches (not reproducible; use --max-boxes)")
      << "\n";
  for (const bounds::MethodTable& t : r.tables) {
    if (t.method != r.method) continue;
    out << "\nTable 1, " << bounds::ToString(t.method) << " (paper as printed | provable; limits printed on the safe side)\n";
    for (const bounds::BoundEntry& e : t.rows) {
      const auto show = [&](const std::optional<bounds::Interval>& v, bool provable) -> std::string {
        if (!v) return "-";
        if (bounds::IsEmpty(*v)) return "empty";
        if (!provable) return I6(*v);
        if (e.kind == "upper-limit") return "<= " + FormatDown(v->lower(), 6);
        if (e.kind == "lower-limit") return ">= " + FormatUp(v->upper(), 6);
        return I6(*v);
      };
      std::string errata;
      for (const std::string& id : e.errata) errata += (errata.empty() ? "" : ",") + id;
      out << "  " << e.key << ": paper " << show(e.paper, false) << " | provable " << show(e.provable, true)
          << (errata.empty() ? "" : "  [" + errata + "]") << "\n      " << e.label << "\n";
    }
    if (!t.status.empty()) out << "  status: " << t.status << "\n";
  }
  out << "\nfindings\n";
  for (const bounds::Finding& f : r.certificate.findings)
    if (f.verdict != bounds::Verdict::kCertified || f.check.rfind("enclosure", 0) != 0)
      out << "  " << bounds::ToString(f.verdict) << "  " << f.check << (f.reason.empty() ? "" : "  (" + f.reason + ")") << "\n";
  out << "\nverdict: " << bounds::ToString(r.certificate.verdict);
  if (!r.certificate.reason.empty()) out << " (" << r.certificate.reason << ")";
  out << "\n";
  if (r.counterexample) {
    out << "  counterexample x = " << Point(r.counterexample->x) << ", |x| = " << FormatUp(r.counterexample->norm, 6)
        << "\n  min over u in U of D_{f(x,u)} L(x) in " << I6(r.counterexample->min_dini)
        << " >= 0: no input decreases L there\n";
    if (!r.counterexample->why_in_annulus.empty())
      out << "  in the decay annulus of every certificate: " << r.counterexample->why_in_annulus << "\n";
  }
  if (r.certificate.verdict == bounds::Verdict::kCertified) {
    // The claim of the deciding construction (the paper's when it decided).
    const bounds::ConstructionResult* c = r.Chosen();
    const bounds::Interval& S = c ? c->region.S : r.S;
    const bounds::Interval& s = c ? c->region.s : r.s;
    out << "  certified" << (c && c->construction != "paper" ? " (" + c->construction + ")" : std::string())
        << ": from |x0| <= " << FormatDown(S.lower(), 6) << " into |x| <= " << FormatUp(s.upper(), 6)
        << " with delta = " << FormatDown((c ? c->delta : r.delta).lower(), 6)
        << ", ebar <= " << FormatDown((c ? c->ebar : r.ebar).lower(), 6)
        << ", qbar <= " << FormatDown((c ? c->qbar : r.qbar).lower(), 6) << "\n";
  }
  out << "  time " << FormatUp(r.seconds, 3) << " s\n";
  PrintConstructions(out, r);
}

int ExitCode(bounds::Verdict v) {
  switch (v) {
    case bounds::Verdict::kCertified: return kExitCertified;
    case bounds::Verdict::kRefuted: return kExitRefuted;
    case bounds::Verdict::kInconclusive: return kExitInconclusive;
  }
  return kExitInconclusive;
}

int RunCheck(const CheckOptions& o) {
  if (o.problem.empty()) throw bounds::UsageError("--problem is required");
  const auto t0 = std::chrono::steady_clock::now();
  CheckOutputPaths("--json", o.json_path, "--report", o.report_path);
  std::ostream& text = TextStream(o.json_path);
  // --budget-seconds (--find-S-budget-seconds with --find-S) covers loading the problem too.
  const double total_budget = o.find_S ? o.find_S_budget_seconds : o.budget_seconds;
  clf::LoadLimits limits;
  if (std::isfinite(total_budget) && total_budget > 0.0)
    limits.deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(total_budget));
  std::unique_ptr<bounds::Problem> p;
  try {
    p = clf::MakeProblem(o.problem, limits);
  } catch (const clf::LoadBudgetExhausted& e) {
    std::cerr << "bounds-check: " << e.what() << " (--budget-seconds " << total_budget << ")\n";
    text << "INCONCLUSIVE (time-limit: loading the problem)\n";
    return kExitInconclusive;
  }
  const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bounds::CertifyOptions co;
  co.method = o.method;
  co.construction = o.construction;
  co.S = ParseDecimal("S", o.S);
  co.s = ParseDecimal("s", o.s);
  co.ehat = ParseDecimal("ehat", o.ehat);
  co.qhat = ParseDecimal("qhat", o.qhat);
  co.delta = ParseDecimal("delta", o.delta);
  co.r = ParseDecimal("r", o.r);
  co.alpha = ParseDecimal("alpha", o.alpha);
  if (auto m = ParseDecimal("margin", o.margin)) co.margin = m->upper();
  co.tol = o.tol;
  // What loading used is taken from the budget (at least 1 ms is left, so that an exhausted
  // budget ends the searches at once with time-limit).
  // Invalid values pass unchanged to Validate below.
  const bool budget_valid = std::isfinite(o.budget_seconds) && o.budget_seconds > 0.0;
  co.budget_seconds = o.find_S || !budget_valid ? o.budget_seconds : std::max(1e-3, o.budget_seconds - load_seconds);
  double find_S_budget_seconds = o.find_S_budget_seconds;
  if (o.max_boxes_given) {
    // The deterministic budget: boxes first, seconds only when asked for as well.
    co.max_boxes = o.max_boxes;
    if (!o.budget_seconds_given) co.budget_seconds = std::numeric_limits<double>::infinity();
    if (!o.find_S_budget_given) find_S_budget_seconds = std::numeric_limits<double>::infinity();
  }
  co.parallel = !o.serial;
  if (auto msg = co.Validate()) throw bounds::UsageError(*msg);
  const bounds::ProblemDefaults def = p->defaults();
  const double S_eff = co.S ? co.S->lower() : def.S;
  const double s_eff = co.s ? co.s->upper() : def.s;
  if (!(s_eff < S_eff)) throw bounds::UsageError("s must be smaller than S");
  reports::Provenance pv;
  pv.command_line = FullCommandLine().empty() ? o.command_line : FullCommandLine();
  if (std::isfinite(co.budget_seconds)) pv.budget_seconds = co.budget_seconds;
  pv.tolerances["rel_tol"] = o.tol;
  pv.budgets["max_boxes_per_search"] = co.max_boxes ? *co.max_boxes : bounds::QuantityOptions{}.max_boxes;
  pv.budgets["threads"] = o.serial ? 1 : std::max(1u, std::thread::hardware_concurrency());
  // Progress on stderr: only on a terminal and without --quiet (bounds/progress.h).
  bounds::Progress progress({.quiet = o.quiet});
  co.progress = &progress;
  nlohmann::json doc;
  bounds::Verdict verdict;
  if (o.find_S) {
    if (std::isfinite(find_S_budget_seconds)) pv.find_S_budget_seconds = find_S_budget_seconds;
    const bounds::FindSResult fs = bounds::FindS(*p, co, find_S_budget_seconds);
    progress.Finish();
    pv.phases.emplace_back("find-S", fs.seconds);
    pv.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    doc = reports::FindSJson(fs, pv);
    if (!o.quiet) {
      text << "--find-S: " << fs.trials.size() << " trials in " << bounds::FormatUp(fs.seconds, 3) << " s\n";
      for (const bounds::FindSTrial& t : fs.trials)
        text << "  S = " << bounds::FormatExact(t.S) << ": " << bounds::ToString(t.verdict)
             << (t.reason.empty() ? "" : " (" + t.reason + ")") << ", wbar >= "
             << (std::isfinite(t.wbar_lower) ? bounds::FormatDown(t.wbar_lower, 6) : "n/a") << "\n";
    }
    // The answer of --find-S, printed with --quiet too.
    if (fs.S_max) text << "S_max = " << bounds::FormatDown(*fs.S_max, 6) << " (" << fs.reason << ")\n";
    else text << "no S certified: " << fs.reason << "\n";
    if (!o.quiet) {
      const bounds::CertifyResult* base = fs.at_S_max ? &*fs.at_S_max : fs.best_attempt ? &*fs.best_attempt : nullptr;
      if (base) {
        text << (fs.at_S_max ? "\nat S_max:\n" : "\nbest attempt (not certified):\n");
        PrintResult(text, *base);
      }
    }
    verdict = fs.S_max ? bounds::Verdict::kCertified
                       : (fs.best_attempt ? fs.best_attempt->certificate.verdict : bounds::Verdict::kInconclusive);
  } else {
    bounds::CertifyResult r = bounds::Certify(*p, co);
    // The budget the user gave covered loading the problem too; report that one.
    if (budget_valid && o.budget_seconds_given) r.budget_seconds = o.budget_seconds;
    progress.Finish();
    pv.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    doc = reports::CertificationJson(r, pv);
    if (!o.quiet) PrintResult(text, r);
    verdict = r.certificate.verdict;
  }
  if (!o.json_path.empty()) reports::WriteJsonTo(doc, o.json_path);
  if (!o.report_path.empty()) reports::WriteReportFiles(doc, o.report_path);
  if (o.quiet) text << bounds::ToString(verdict) << "\n";
  return ExitCode(verdict);
}

const bool kRegistered = Register([](CLI::App& root, Dispatch& d) {
  auto o = std::make_shared<CheckOptions>();
  root.add_option("--method", o->method, "obc | dia | infc (default obc)")
      ->check(CLI::IsMember(MethodNames()));
  root.add_option("--construction", o->construction,
                  "which construction decides the verdict: " + ConstructionIds() +
                      " or best (every registered one runs; the certified one with the largest delta "
                      "wins, else a refutation, else inconclusive; default paper)");
  root.add_option("--problem", o->problem, "built-in problem (endi, ni, e1..e5) or problem file");
  root.add_option("--S", o->S, "starting radius S (default: the problem's)");
  root.add_option("--s", o->s, "target radius s (default: the problem's)");
  root.add_option("--ehat", o->ehat, "a-priori measurement-error bound (default s/8)");
  root.add_option("--qhat", o->qhat, "a-priori disturbance bound (default s/8)");
  root.add_option("--delta", o->delta,
                  "sampling period (default: the largest admissible, at most the problem's delta)");
  root.add_option("--r", o->r, "DiA aiming radius (default: the problem's)");
  root.add_option("--alpha", o->alpha, "InfC parameter (default: the problem's)");
  root.add_option("--margin", o->margin, "Rc = Sstar + margin (default ehat + qhat)");
  root.add_option("--tol", o->tol, "relative tolerance of every search (default 1e-3)")->check(NumberBetween(0, 1));
  root.add_option("--budget-seconds", o->budget_seconds, "wall-clock budget of one certification (default 8)")
      ->check(PositiveNumber());
  root.add_option("--find-S-budget-seconds", o->find_S_budget_seconds, "total budget of --find-S (default 240)")
      ->check(PositiveNumber());
  root.add_option("--max-boxes", o->max_boxes,
                  "deterministic budget: boxes of each branch and bound; without --budget-seconds "
                  "(--find-S-budget-seconds) the clock is off and results are identical on every machine "
                  "and with --serial (default: none, 4e6 boxes under the time budget)")
      ->check(IntegerBetween(1, std::numeric_limits<long>::max()));
  root.add_option("--json", o->json_path, "write the result document (JSON) to FILE ('-' for stdout)");
  root.add_option("--report", o->report_path, "write an HTML report (and a Markdown summary) to FILE.html");
  root.add_flag("--quiet,-q", o->quiet, "print only the verdict (and with --find-S the S_max line), no progress on stderr");
  root.add_flag("--find-S", o->find_S, "search the largest certified S (bisection on certified verdicts)");
  root.add_flag("--serial", o->serial, "use one core");
  d.OnRoot([o, &root] {
    // The effective command line, rebuilt from the parsed options (main owns argv).
    std::string cl = "bounds-check";
    for (const CLI::Option* opt : root.get_options()) {
      if (opt->count() == 0 || opt->get_name() == "--help") continue;
      cl += " " + opt->get_name();
      if (opt->get_type_size() != 0)
        for (const std::string& v : opt->results()) cl += " " + v;
    }
    o->command_line = cl;
    o->max_boxes_given = root.get_option("--max-boxes")->count() > 0;
    o->budget_seconds_given = root.get_option("--budget-seconds")->count() > 0;
    o->find_S_budget_given = root.get_option("--find-S-budget-seconds")->count() > 0;
    return RunCheck(*o);
  });
});

}  // namespace

}  // namespace fbv::cli

#include "reports/verify_json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include "bounds/errors.h"

namespace fbv::reports {

namespace {

using nlohmann::json;

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json VecJson(const verify::Vec& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(Num(v[i]));
  return a;
}

json Series(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(Num(x));
  return a;
}

json SamplesJson(const std::vector<verify::Vec>& samples) {
  json a = json::array();
  for (const verify::Vec& x : samples) a.push_back(VecJson(x));
  return a;
}

json ControllerJson(const verify::ControllerParams& c) {
  return {{"delta", c.delta}, {"r", c.r}, {"alpha", c.alpha}, {"solver", verify::SolverPathName(c.path)}};
}

json SetupJson(const verify::ReproduceSetup& s) {
  return {{"name", s.name}, {"canonical", verify::CanonicalSetupName(s)},
          {"description", s.description}, {"initial", verify::InitialKindName(s.initial)},
          {"x0", s.x0.size() > 0 ? VecJson(s.x0) : json("paper state")}, {"T", s.T},
          {"metric_mean", verify::MetricMeanName(s.metric.mean)},
          {"metric_time", verify::MetricTimeName(s.metric.time)},
          {"noise", s.noise_on_sphere ? "sphere" : "ball"}};
}

json CellsJson(const std::vector<verify::ReproduceCell>& cells) {
  json out = json::array();
  for (const verify::ReproduceCell& c : cells) {
    json cell = {{"method", verify::MethodName(c.method)}, {"delta", c.delta}, {"ebar", c.ebar},
                 {"qbar", c.qbar}, {"M", Num(c.M)}, {"D", Num(c.D)},
                 {"paper_M", c.has_paper ? Num(c.paper_M) : json(nullptr)},
                 {"paper_D", c.has_paper ? Num(c.paper_D) : json(nullptr)},
                 {"seconds_per_run", c.seconds_per_run}, {"diverged_runs", c.diverged_runs},
                 {"runs_L_increased", c.runs_L_increased}, {"max_final_norm", Num(c.max_final_norm)}};
    if (!c.times.empty()) {
      cell["curves"] = {{"t", Series(c.times)}, {"mean_norm", Series(c.mean_norm)}, {"std_norm", Series(c.std_norm)}};
      if (!c.mean_of_norms.empty())
        cell["curves"]["mean_of_norms"] = Series(c.mean_of_norms), cell["curves"]["std_of_norms"] = Series(c.std_of_norms);
    }
    out.push_back(cell);
  }
  return out;
}

json ClaimsJson(const std::vector<verify::Claim>& claims) {
  json out = json::array();
  for (const verify::Claim& c : claims)
    out.push_back({{"id", c.id}, {"statement", c.statement}, {"cells", c.of},
                   {"ours_holds_in", c.ours_count}, {"paper_holds_in", c.paper_count},
                   {"ours_holds", c.ours_holds}, {"paper_holds", c.paper_holds},
                   {"evidence", c.evidence}});
  return out;
}

}  // namespace

int VerifyExitCode(const verify::LemmaCheckReport& report) {
  const verify::LemmaCheckTally t = verify::Tally(report);
  if (t.provable_violated > 0) return 1;
  if (t.provable_held == 0) return 2;
  return 0;
}

std::string VerifyOutcome(int exit_code) {
  return exit_code == 1 ? "violated" : exit_code == 2 ? "not-checked" : "no-violation";
}

json VerifyToJson(const std::string& problem, const verify::LemmaCheckOptions& o,
                  const verify::LemmaCheckReport& report, const Provenance& pv) {
  const verify::LemmaConstants& k = report.constants;
  json doc = {{"command", "verify"}, {"schema_version", 1}, {"problem", problem},
              {"method", verify::MethodName(o.method)}};
  json params = ControllerJson(o.controller);
  params["ebar"] = o.ebar, params["qbar"] = o.qbar, params["samples"] = o.samples;
  params["seed"] = o.seed, params["tol"] = o.tol;
  doc["parameters"] = params;
  doc["constants"] = {{"source", k.source}, {"certified", k.certified},
                      {"certified_unavailable", k.certified_unavailable}, {"S", Num(k.S)}, {"s", Num(k.s)},
                      {"ehat", Num(k.ehat)}, {"qhat", Num(k.qhat)}, {"Lhat", Num(k.Lhat)},
                      {"Sstar", Num(k.Sstar)}, {"Lhatstar", Num(k.Lhatstar)}, {"LipL", Num(k.LipL)},
                      {"Lipf", Num(k.Lipf)}, {"Mtilde", Num(k.Mtilde)}, {"shat", Num(k.shat)},
                      {"lhat", Num(k.lhat)}, {"sstar", Num(k.sstar)}, {"wbar", Num(k.wbar)},
                      {"Rc", Num(k.Rc)}};
  json checks = json::array();
  json not_checked = json::array();
  for (const verify::CheckResult& c : report.checks) {
    checks.push_back({{"name", c.name}, {"version", c.version}, {"inequality", c.inequality},
                      {"samples", c.samples}, {"violations", c.violations}, {"skipped", c.skipped},
                      {"min_slack", Num(c.min_slack)}, {"witness", VecJson(c.witness)},
                      {"hypotheses_met", c.hypotheses_met}, {"hypotheses", c.hypotheses},
                      {"status", verify::ToString(c.status)}, {"status_reason", c.status_reason},
                      {"non_finite", c.non_finite}});
    if (c.status != verify::CheckStatus::kHeld && c.status != verify::CheckStatus::kViolated)
      not_checked.push_back(c.name + " (" + c.version + "): " + c.status_reason);
  }
  const verify::LemmaCheckTally t = verify::Tally(report);
  doc["checks"] = checks;
  doc["summary"] = {{"paper_rows_violated", t.paper_with_violations},
                    {"provable_rows_violated_with_hypotheses_met", t.provable_violated},
                    {"provable_rows_violated_with_hypotheses_unmet", t.provable_not_checked_with_violations},
                    {"provable_rows", t.provable},
                    {"provable_rows_held", t.provable_held},
                    {"provable_rows_not_checked", t.provable_not_checked},
                    {"paper_rows_held", t.paper_held},
                    {"paper_rows_violated_with_hypotheses_met", t.paper_violated},
                    {"paper_rows_not_checked", t.paper_not_checked},
                    {"rows_not_checked", not_checked},
                    {"seconds", report.seconds},
                    {"note", "sampling finds candidates only; nothing here is certified"}};
  const int exit_code = VerifyExitCode(report);
  doc["summary"]["outcome"] = VerifyOutcome(exit_code);
  doc["summary"]["exit_code"] = exit_code;
  Provenance full = pv;
  if (!full.seeds.contains("samples")) full.seeds["samples"] = o.seed;
  full.tolerances["violation_tol"] = o.tol;
  full.budgets["samples"] = o.samples;
  if (full.phases.empty()) full.phases.emplace_back("lemma checks", report.seconds);
  if (!(full.wall_seconds > 0)) full.wall_seconds = report.seconds;
  doc["provenance"] = ProvenanceJson(full);
  return doc;
}

json SimulateToJson(const std::string& problem, const verify::SimulationOptions& o,
                    const verify::SimulationResult& r, const Provenance& pv) {
  json doc = {{"command", "simulate"}, {"schema_version", 1}, {"problem", problem},
              {"method", verify::MethodName(o.method)}};
  json params = ControllerJson(o.controller);
  params["ebar"] = o.ebar, params["qbar"] = o.qbar, params["T"] = o.T, params["runs"] = o.runs;
  params["seed"] = o.seed, params["S"] = o.S, params["noise"] = verify::NoiseModelName(o);
  params["initial"] = o.initial_states.empty() ? "random" : "given";
  params["metric_mean"] = verify::MetricMeanName(o.metric.mean);
  params["metric_time"] = verify::MetricTimeName(o.metric.time);
  doc["parameters"] = params;
  doc["M"] = Num(r.M);
  doc["D"] = Num(r.D);
  doc["seconds_per_run"] = r.seconds_per_run;
  doc["integrator"] = r.integrator;
  json runs = json::array();
  for (const verify::RunResult& run : r.runs)
    runs.push_back({{"final_norm", Num(run.final_norm)}, {"max_norm", Num(run.max_norm)},
                    {"seconds", run.seconds}, {"diverged", run.diverged},
                    {"x0", VecJson(run.samples.front())}, {"x_final", VecJson(run.samples.back())},
                    {"first_L_increase", run.first_L_increase},
                    {"L_max", Num(run.L.empty() ? 0.0 : *std::max_element(run.L.begin(), run.L.end()))},
                    {"L", Series(run.L)}, {"samples", SamplesJson(run.samples)}});
  doc["runs"] = runs;
  doc["curves"] = {{"t", Series(r.times)}, {"mean_norm", Series(r.mean_norm)}, {"std_norm", Series(r.std_norm)},
                   {"mean_of_norms", Series(r.mean_of_norms)}, {"std_of_norms", Series(r.std_of_norms)}};
  Provenance full = pv;
  if (!full.seeds.contains("initial_states_and_noise")) full.seeds["initial_states_and_noise"] = o.seed;
  if (r.integrator != "exact") full.tolerances["odeint_abs_rel"] = verify::kOdeintTolerance;
  full.budgets["runs"] = o.runs, full.budgets["T"] = o.T, full.budgets["threads"] = o.threads;
  double run_seconds = 0;
  for (const verify::RunResult& run : r.runs) run_seconds += run.seconds;
  if (full.phases.empty()) full.phases.emplace_back("simulate (sum over runs)", run_seconds);
  doc["provenance"] = ProvenanceJson(full);
  return doc;
}

json ReproduceToJson(const verify::ReproduceOptions& o, const verify::ReproduceResult& r,
                     const Provenance& pv, const ReproduceFitReport* fit) {
  json doc = {{"command", "reproduce"}, {"schema_version", 1}, {"problem", o.problem}};
  const verify::ReproduceSetup& s = r.setup;
  const bool mean_of_norms = s.metric.mean == verify::MetricMean::kMeanOfNorms;
  const std::string at = s.metric.time == verify::MetricTime::kFinal ? "(T)" : "(t) averaged over the samples";
  doc["parameters"] = {{"T", s.T}, {"runs", o.runs}, {"seed", o.seed}, {"r", o.r}, {"alpha", o.alpha},
                       {"deltas", o.deltas}, {"noise_levels", o.noise_levels},
                       {"noise", std::string("uniform ") + (s.noise_on_sphere ? "on the sphere" : "in the ball") +
                                     ", i.i.d. per sample, same for every method"},
                       {"initial_states", s.initial == verify::InitialKind::kRandom
                                              ? "S g/|g|, g ~ N(0, I) seeded; state 0 = (-1, 0.5, 0.2, 0.1, 0.1)"
                                              : "every run from one state (setup.x0)"},
                       {"metrics", mean_of_norms ? "M = mean_i |x^i" + at + "|, D = std_i |x^i" + at + "|"
                                                 : "M = |mean_i x^i" + at + "|, D = |std_i x^i" + at + "|"},
                       {"solver", "structured"}, {"integrator", r.integrator}};
  doc["setup"] = SetupJson(s);
  doc["cells"] = CellsJson(r.cells);
  json table2 = json::array();
  for (const verify::Table2Row& t : r.table2)
    table2.push_back({{"method", verify::MethodName(t.method)}, {"delta", t.delta},
                      {"seconds_per_initial_value", t.seconds_per_run},
                      {"paper_seconds_per_initial_value", Num(t.paper_seconds)}, {"speedup", Num(t.speedup)}});
  doc["table2"] = table2;
  doc["claims"] = ClaimsJson(r.claims);
  if (fit != nullptr) {
    json candidates = json::array();
    for (const verify::SetupFit& f : fit->fits)
      candidates.push_back({{"setup", verify::CanonicalSetupName(f.setup)}, {"cells", f.cells},
                            {"median_rel_error_M", Num(f.median_rel_error_M)},
                            {"median_rel_error_D", Num(f.median_rel_error_D)}, {"score", Num(f.score)},
                            {"claims_holding", f.claims_holding}, {"claims_agreeing", f.claims_agreeing},
                            {"claim_cells_holding", f.claim_cells_holding}, {"claim_cells", f.claim_cells},
                            {"claims", f.claims}});
    doc["fit"] = {{"candidates", candidates},
                  {"best_setup", SetupJson(fit->best.setup)},
                  {"best_cells", CellsJson(fit->best.cells)},
                  {"best_claims", ClaimsJson(fit->best.claims)},
                  {"note", "score = median relative error of M + that of D over the cells with a "
                           "paper value; candidates best first"}};
  }
  doc["wall_seconds"] = r.wall_seconds;
  doc["threads"] = r.threads;
  Provenance full = pv;
  if (!full.seeds.contains("initial_states_and_noise")) full.seeds["initial_states_and_noise"] = o.seed;
  if (r.integrator != "exact") full.tolerances["odeint_abs_rel"] = verify::kOdeintTolerance;
  full.budgets["runs_per_cell"] = o.runs, full.budgets["T"] = s.T, full.budgets["threads"] = r.threads;
  full.budgets["cells"] = r.cells.size();
  if (full.phases.empty()) full.phases.emplace_back("reproduce", r.wall_seconds);
  if (!(full.wall_seconds > 0)) full.wall_seconds = r.wall_seconds;
  doc["provenance"] = ProvenanceJson(full);
  return doc;
}

void WriteJsonTo(const json& doc, const std::string& path) {
  const std::string text = doc.dump(2) + "\n";  // before opening: a failed dump leaves no empty file
  if (path == "-") {
    std::cout << text << std::flush;
    if (!std::cout) throw bounds::OutputError("cannot write the JSON document to stdout");
    return;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw bounds::OutputError("cannot create " + path);
  out << text;
  out.close();
  if (!out) throw bounds::OutputError("cannot write " + path);
}

}  // namespace fbv::reports

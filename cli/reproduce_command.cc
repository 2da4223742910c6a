// `bounds-check reproduce [--json FILE] [--report FILE.html]`: the seed's case-study grid
// (3 methods x delta in {0.5, 0.25} x ebar, qbar in {0, 0.01, 0.1, 1} x 20 initial states), with
// Tables 2-4 beside the seed's and its qualitative claims checked on both.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "bounds/errors.h"
#include "bounds/progress.h"
#include "cli/command.h"
#include "cli/output.h"
#include "reports/report.h"
#include "reports/verify_json.h"
#include "verify/reproduce.h"

namespace fbv::cli {
namespace {

struct ReproduceCliOptions {
  verify::ReproduceOptions repro;
  std::string json_path, report_path;
  bool quiet = false;
};

void PrintTables(std::ostream& out, const verify::ReproduceResult& r) {
  out << std::fixed << std::setprecision(4);
  out << "Tables 3/4: M and D at t = T, ours (paper)\n";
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

int RunReproduce(ReproduceCliOptions o) {
  CheckOutputPaths("--json", o.json_path, "--report", o.report_path);
  if (o.repro.threads <= 0) o.repro.threads = std::max(1u, std::thread::hardware_concurrency());
  // Progress on stderr (runs done of cells x runs, cells done, ETA): terminal only, not --quiet.
  bounds::Progress progress({.quiet = o.quiet});
  o.repro.progress = &progress;
  const verify::ReproduceResult result = verify::Reproduce(o.repro);
  progress.Finish();
  o.repro.progress = nullptr;
  reports::Provenance pv;
  pv.command_line = FullCommandLine();
  pv.wall_seconds = result.wall_seconds;
  const nlohmann::json doc = reports::ReproduceToJson(o.repro, result, pv);
  if (!o.json_path.empty()) reports::WriteJsonTo(doc, o.json_path);
  if (!o.report_path.empty()) reports::WriteReportFiles(doc, o.report_path);
  if (!o.quiet) PrintTables(o.json_path == "-" ? std::cerr : std::cout, result);
  return kExitCertified;  // no verdict
}

const bool kRegistered = Register([](CLI::App& root, Dispatch& dispatch) {
  auto o = std::make_shared<ReproduceCliOptions>();
  o->repro.threads = 0;
  auto* sub = root.add_subcommand("reproduce", "Reproduce the seed's case study (Tables 2-4)");
  sub->add_option("--problem", o->repro.problem, "problem (default endi)");
  sub->add_option("--T", o->repro.T, "horizon (default 20; at most 1e7 sampling steps)")->check(PositiveNumber());
  sub->add_option("--runs", o->repro.runs, "initial states per cell (default 20)")->check(IntegerBetween(1, kMaxIntOption));
  sub->add_option("--seed", o->repro.seed, "seed of initial states and noise (default 1)")->check(UnsignedInteger());
  sub->add_option("--threads", o->repro.threads, "worker threads (default: all cores)")
      ->check(IntegerBetween(1, kMaxThreads));
  sub->add_option("--json", o->json_path, "write the result JSON to FILE ('-' for stdout)");
  sub->add_option("--report", o->report_path, "write an HTML report (and .md) to FILE");
  sub->add_flag("-q,--quiet", o->quiet, "no tables, no progress");
  dispatch.OnSubcommand(sub, [o] { return RunReproduce(*o); });
});

}  // namespace
}  // namespace fbv::cli

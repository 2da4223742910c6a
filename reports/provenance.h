#pragma once
/// @file
/// The provenance block every result document carries (main job, verify, simulate, reproduce):
///   provenance.{tool_version, version, git_commit, command_line, seeds, tolerances, budgets,
///               machine.{hostname, cores, cpu_model, os}, phases.{<name>: seconds},
///               wall_seconds}
/// Facts about the run that are not part of the mathematics; the only nondeterministic part of
/// a result besides the timing fields.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace fbv::reports {

/// What the command knows about its run. Empty objects are written as {}.
struct Provenance {
  std::string command_line;        ///< the full command line (argv, shell-quoted)
  double budget_seconds = 0.0;     ///< main job: --budget-seconds (also under budgets)
  double find_S_budget_seconds = 0.0;
  double wall_seconds = 0.0;       ///< wall time of the whole command
  nlohmann::json seeds = nlohmann::json::object();       ///< every seed used, by name
  nlohmann::json tolerances = nlohmann::json::object();  ///< tolerances, by name
  nlohmann::json budgets = nlohmann::json::object();     ///< budgets (seconds, boxes, samples, runs)
  std::vector<std::pair<std::string, double>> phases;    ///< wall time of each phase, in order
};

/// {hostname, cores, cpu_model, os} of this machine (cpu_model from /proc/cpuinfo, "unknown"
/// when unavailable).
nlohmann::json MachineJson();

/// The provenance object: tool version and commit of this build, the machine, and `p`.
/// `budget_seconds` / `find_S_budget_seconds` are added to budgets when positive.
nlohmann::json ProvenanceJson(const Provenance& p);

/// argv as one line, each argument shell-quoted when it holds characters the shell would
/// interpret ("bounds-check --problem 'my file.yaml'").
std::string QuoteCommandLine(int argc, const char* const* argv);

}  // namespace fbv::reports

#include "reports/provenance.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <cctype>
#include <fstream>
#include <string_view>
#include <thread>

#include "bounds/interval.h"
#include "bounds/version.h"

namespace fbv::reports {

namespace {

std::string CpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) break;
    const auto begin = line.find_first_not_of(" \t", colon + 1);
    return begin == std::string::npos ? "unknown" : line.substr(begin);
  }
  return "unknown";
}

std::string Quote(const std::string& arg) {
  if (arg.empty()) return "''";
  constexpr std::string_view kSafe = "-_./:=,+@%";
  bool plain = true;
  for (char c : arg)
    plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || kSafe.find(c) != kSafe.npos);
  if (plain) return arg;
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

nlohmann::json MachineJson() {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  utsname u{};
  std::string os = "unknown";
  if (uname(&u) == 0) os = std::string(u.sysname) + " " + u.release + " " + u.machine;
  return {{"hostname", host[0] ? std::string(host) : std::string("unknown")},
          {"cores", std::thread::hardware_concurrency()},
          {"cpu_model", CpuModel()},
          {"os", os}};
}

nlohmann::json ProvenanceJson(const Provenance& p) {
  nlohmann::json budgets = p.budgets.is_object() ? p.budgets : nlohmann::json::object();
  if (p.budget_seconds > 0) budgets["budget_seconds"] = p.budget_seconds;
  if (p.find_S_budget_seconds > 0) budgets["find_S_budget_seconds"] = p.find_S_budget_seconds;
  nlohmann::json tolerances = p.tolerances.is_object() ? p.tolerances : nlohmann::json::object();
  tolerances["transcendental_widening_ulps"] = bounds::kTranscUlps;
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& [name, seconds] : p.phases) phases[name] = seconds;
  return {{"tool_version", bounds::Version()},
          {"version", bounds::Version()},
          {"git_commit", bounds::GitCommit()},
          {"command_line", p.command_line},
          {"seeds", p.seeds.is_object() ? p.seeds : nlohmann::json::object()},
          {"tolerances", tolerances},
          {"budgets", budgets},
          {"machine", MachineJson()},
          {"phases", phases},
          {"wall_seconds", p.wall_seconds}};
}

std::string QuoteCommandLine(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) line += (i ? " " : "") + Quote(argv[i] ? argv[i] : "");
  return line;
}

}  // namespace fbv::reports

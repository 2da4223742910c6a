#pragma once
/// @file
/// Registration of the CLI's commands. Each command lives in its own cli/<name>_command.cc and
/// registers itself at static-initialisation time:
///
///   static const bool kRegistered = fbv::cli::Register([](CLI::App& root, fbv::cli::Dispatch& d) {
///     auto* sub = root.add_subcommand("eval", "Evaluate L, w and u at a point or over a box");
///     auto opts = std::make_shared<EvalOptions>();
///     sub->add_option("--problem", opts->problem, "...")->required();
///     d.OnSubcommand(sub, [opts] { return RunEval(*opts); });
///   });
///
/// The main job (no subcommand: `bounds-check --method obc --problem endi`) adds its options to
/// the root app and calls d.OnRoot. A runner returns the process exit code (0 CERTIFIED,
/// 1 REFUTED, 2 INCONCLUSIVE, or 0 for commands without a verdict) and throws
/// bounds::UsageError / bounds::InputError for bad input, bounds::OutputError for an output that
/// cannot be written (cli/output.h checks the paths before the computation).

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace fbv::cli {

/// Exit codes (BSD sysexits for the errors).
inline constexpr int kExitCertified = 0;
inline constexpr int kExitRefuted = 1;
inline constexpr int kExitInconclusive = 2;
inline constexpr int kExitUsage = 64;
inline constexpr int kExitInput = 65;
inline constexpr int kExitInternal = 70;
inline constexpr int kExitCannotCreate = 73;  ///< an output file cannot be created or written

/// Collects what to run once the command line is parsed.
class Dispatch {
 public:
  using Runner = std::function<int()>;
  /// Run `run` when `sub` was given on the command line.
  void OnSubcommand(CLI::App* sub, Runner run) { subs_.emplace_back(sub, std::move(run)); }
  /// Run `run` when no subcommand was given.
  void OnRoot(Runner run) { root_ = std::move(run); }

  /// The runner selected by the parsed command line, or nullptr.
  Runner Selected() const {
    for (const auto& [sub, run] : subs_)
      if (sub->parsed()) return run;
    return root_;
  }

 private:
  std::vector<std::pair<CLI::App*, Runner>> subs_;
  Runner root_;
};

using Setup = std::function<void(CLI::App& root, Dispatch& dispatch)>;

/// The full command line of this process (argv, shell-quoted), for provenance; set by main.
const std::string& FullCommandLine();
void SetFullCommandLine(std::string line);

/// Adds a command; call from a static initialiser. Returns true.
bool Register(Setup setup);

/// All registered setups (in registration order).
const std::vector<Setup>& RegisteredSetups();

}  // namespace fbv::cli

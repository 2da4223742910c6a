// bounds-check: parse, run the selected command, map errors to exit codes.
#include <exception>
#include <iostream>

#include "bounds/errors.h"
#include "bounds/interval.h"
#include "bounds/version.h"
#include "cli/command.h"
#include "reports/provenance.h"

namespace fbv::cli {

namespace {
std::vector<Setup>& Setups() {
  static std::vector<Setup> setups;
  return setups;
}
std::string& CommandLineStorage() {
  static std::string line;
  return line;
}
}  // namespace

const std::string& FullCommandLine() { return CommandLineStorage(); }
void SetFullCommandLine(std::string line) { CommandLineStorage() = std::move(line); }

bool Register(Setup setup) {
  Setups().push_back(std::move(setup));
  return true;
}
const std::vector<Setup>& RegisteredSetups() { return Setups(); }

std::string VersionText() {
  std::string v = std::string("bounds-check ") + bounds::Version() + " (commit " + bounds::GitCommit() + ")\n";
  v += std::string("compiler: ") + __VERSION__ + "\n";
  v += "interval arithmetic: Boost.Interval rounded_arith_opp, -frounding-math, checking_base "
       "(NaN propagates as empty)\n";
  v += "transcendentals: glibc in round-to-nearest widened by " +
       std::to_string(bounds::kTranscUlps) + " ulps per side\n";
  return v;
}

}  // namespace fbv::cli

int main(int argc, char** argv) {
  using namespace fbv;
  CLI::App app{"bounds-check: certified sample-and-hold stabilization bounds (DiA, OBC, InfC)",
               "bounds-check"};
  app.set_version_flag("--version", cli::VersionText());
  app.require_subcommand(0, 1);
  cli::SetFullCommandLine(reports::QuoteCommandLine(argc, argv));
  cli::Dispatch dispatch;
  for (const auto& setup : cli::RegisteredSetups()) setup(app, dispatch);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "bounds-check: " << e.what() << "\nTry 'bounds-check --help'.\n";
    return cli::kExitUsage;
  }
  try {
    const std::string rounding = bounds::RoundingSelfTest();
    if (!rounding.empty()) {
      std::cerr << "bounds-check: the rounding self-test failed (" << rounding
                << "); this build cannot certify anything.\n";
      return cli::kExitInternal;
    }
    auto run = dispatch.Selected();
    if (!run) {
      std::cerr << "bounds-check: nothing to do.\nTry 'bounds-check --help'.\n";
      return cli::kExitUsage;
    }
    return run();
  } catch (const bounds::UsageError& e) {
    std::cerr << "bounds-check: " << e.what() << "\nTry 'bounds-check --help'.\n";
    return cli::kExitUsage;
  } catch (const bounds::InputError& e) {
    std::cerr << "bounds-check: " << e.what() << "\n";
    return cli::kExitInput;
  } catch (const bounds::OutputError& e) {
    std::cerr << "bounds-check: " << e.what() << "\n";
    return cli::kExitCannotCreate;
  } catch (const std::exception& e) {
    std::cerr << "bounds-check: internal error: " << e.what() << "\n";
    return cli::kExitInternal;
  }
}

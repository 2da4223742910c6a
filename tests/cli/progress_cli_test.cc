// Progress on stderr, provenance and --report of every command, and the exit status of
// `verify`, run on the built binary. A terminal for stderr comes from script(1) (util-linux);
// the terminal tests are skipped without it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/test_utilities/cli_runner.h"

namespace {

namespace fs = std::filesystem;

const std::string& kBinary = fbv::test::kBoundsCheck;
using fbv::test::CommandRun;
using fbv::test::ReadFile;

class ProgressCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kBinary)) GTEST_SKIP() << kBinary << " is not built";
    dir_ = fs::temp_directory_path() / ("fbv_progress_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  /// stdout and stderr to separate files (neither is a terminal).
  CommandRun Plain(const std::string& args) {
    const fs::path out = dir_ / "out.txt", err = dir_ / "err.txt";
    const std::string cmd = kBinary + " " + args + " > '" + out.string() + "' 2> '" + err.string() + "' < /dev/null";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFile(out), ReadFile(err)};
  }
  /// The command on a pseudo-terminal (stdout and stderr both), through script(1).
  CommandRun OnTerminal(const std::string& args) {
    const fs::path out = dir_ / "tty.txt";
    const std::string inner = kBinary + " " + args;
    const std::string cmd = "script -qec \"" + inner + "\" /dev/null > '" + out.string() + "' 2>&1 < /dev/null";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFile(out), ""};
  }
  static bool HaveScript() { return std::system("script -V > /dev/null 2>&1") == 0; }
  fs::path dir_;
};

TEST_F(ProgressCliTest, NothingOnStderrWhenItIsNotATerminal) {
  CommandRun r = Plain("--method obc --problem e1 --budget-seconds 2");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("verdict: CERTIFIED"), std::string::npos);
  r = Plain("--method obc --problem e1 --find-S --find-S-budget-seconds 4 --budget-seconds 1");
  EXPECT_EQ(r.err, "");
  r = Plain("simulate --problem e1 --runs 3 --T 2 --delta 0.5");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  r = Plain("reproduce --runs 1 --T 1");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  r = Plain("verify --problem e1 --samples 30");
  EXPECT_EQ(r.err, "");
}

TEST_F(ProgressCliTest, ProgressLineOnATerminalAndNoneWithQuiet) {
  if (!HaveScript()) GTEST_SKIP() << "script(1) is not installed";
  CommandRun r = OnTerminal("--method obc --problem e1 --budget-seconds 2");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  // The first line is printed at once: the first branch and bound (Lhat), counted in boxes.
  EXPECT_NE(r.out.find("\r[Lhat] 0/4000000 boxes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("verdict: CERTIFIED"), std::string::npos) << r.out;

  r = OnTerminal("--method obc --problem e1 --find-S --find-S-budget-seconds 4 --budget-seconds 1");
  EXPECT_NE(r.out.find("[find-S step 1/10, S = "), std::string::npos) << r.out;

  r = OnTerminal("reproduce --runs 2 --T 1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("\r[reproduce] 0/192 runs (0.0%)"), std::string::npos) << r.out;

  r = OnTerminal("--method obc --problem e1 --budget-seconds 2 --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out.find('\r' + std::string("[")), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CERTIFIED"), std::string::npos) << r.out;
  r = OnTerminal("reproduce --runs 1 --T 1 --quiet");
  EXPECT_EQ(r.out.find("[reproduce]"), std::string::npos) << r.out;
}

void ExpectProvenance(const nlohmann::json& doc, const std::string& command_word) {
  ASSERT_TRUE(doc.contains("provenance")) << doc.dump().substr(0, 300);
  const nlohmann::json& p = doc["provenance"];
  for (const char* k : {"tool_version", "git_commit", "command_line", "seeds", "tolerances", "budgets",
                        "machine", "phases", "wall_seconds"})
    EXPECT_TRUE(p.contains(k)) << command_word << ": " << k;
  EXPECT_NE(p["command_line"].get<std::string>().find(command_word), std::string::npos) << p["command_line"];
  for (const char* k : {"hostname", "cores", "cpu_model"}) EXPECT_TRUE(p["machine"].contains(k)) << k;
  EXPECT_GE(p["machine"]["cores"].get<int>(), 1);
  EXPECT_FALSE(p["phases"].empty()) << command_word;
  EXPECT_GT(p["wall_seconds"].get<double>(), 0.0) << command_word;
}

TEST_F(ProgressCliTest, EveryCommandWritesProvenanceAndAReportThatRendersAgain) {
  struct Case {
    std::string name, args, word;
  };
  const Case cases[] = {
      {"certify", "--method obc --problem e1 --budget-seconds 2", "--problem e1"},
      {"verify", "verify --problem e2 --samples 60 --seed 3", "verify"},
      {"simulate", "simulate --problem endi --runs 3 --T 2 --delta 0.5 --seed 5", "simulate"},
      {"reproduce", "reproduce --runs 1 --T 1", "reproduce"},
  };
  for (const Case& c : cases) {
    const fs::path json = dir_ / (c.name + ".json"), html = dir_ / (c.name + ".html");
    const CommandRun r = Plain(c.args + " --json '" + json.string() + "' --report '" + html.string() + "'");
    EXPECT_TRUE(r.exit_code == 0 || c.name == "verify") << c.name << ": " << r.err;
    ASSERT_TRUE(fs::exists(json)) << c.name << ": " << r.err;
    const nlohmann::json doc = nlohmann::json::parse(ReadFile(json));
    EXPECT_EQ(doc["command"], c.name);
    ExpectProvenance(doc, c.word);
    const std::string page = ReadFile(html);
    EXPECT_NE(page.find("id=\"provenance\""), std::string::npos) << c.name;
    EXPECT_NE(page.find("cpu_model"), std::string::npos) << c.name;
    EXPECT_NE(ReadFile(dir_ / (c.name + ".md")).find("## Provenance"), std::string::npos) << c.name;
    // The saved result renders again with `report`.
    const fs::path again = dir_ / (c.name + "_again.html");
    const CommandRun rr = Plain("report '" + json.string() + "' -o '" + again.string() + "'");
    EXPECT_EQ(rr.exit_code, 0) << c.name << ": " << rr.err;
    EXPECT_EQ(ReadFile(again), page) << c.name;
  }
}

TEST_F(ProgressCliTest, VerifyExitStatusFollowsTheProvableRowsAndPrintsASummary) {
  const fs::path json = dir_ / "v.json";
  const CommandRun r = Plain("verify --problem e2 --samples 90 --json '" + json.string() + "'");
  const nlohmann::json doc = nlohmann::json::parse(ReadFile(json));
  const int violated = doc["summary"]["provable_rows_violated_with_hypotheses_met"].get<int>();
  EXPECT_EQ(r.exit_code, violated > 0 ? 1 : 0) << r.out << r.err;
  EXPECT_EQ(doc["summary"]["exit_code"], r.exit_code);
  EXPECT_EQ(doc["summary"]["outcome"], violated > 0 ? "violated" : "no-violation");
  // The last line of stdout is the summary, also with --quiet.
  EXPECT_NE(r.out.find("verify obc on e2: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("; exit " + std::to_string(r.exit_code) + "\n"), std::string::npos) << r.out;
  const CommandRun q = Plain("verify --problem e2 --samples 90 --quiet");
  EXPECT_EQ(q.exit_code, r.exit_code);
  EXPECT_EQ(q.out.rfind("verify obc on e2: ", 0), 0u) << q.out;
  EXPECT_EQ(std::count(q.out.begin(), q.out.end(), '\n'), 1) << q.out;
}

}  // namespace

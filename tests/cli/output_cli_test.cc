// Output paths, `--json -` and option validation of every command, run on the built binary
// (cli/output.h): an output that cannot be written exits 73 before the computation, `--json -`
// puts the document on stdout and creates no file "-", a bad option value exits 64 naming that
// option. Also: a problem without any decay (U = [0, 0]) is REFUTED.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_utilities/cli_runner.h"

namespace {

namespace fs = std::filesystem;

const std::string& kBinary = fbv::test::kBoundsCheck;
using fbv::test::CommandRun;
using fbv::test::ReadFile;

class OutputCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kBinary)) GTEST_SKIP() << kBinary << " is not built";
    dir_ = fs::temp_directory_path() / ("fbv_output_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "work");
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  /// Runs in dir_/work (so that a file "-" would land there); stdout and stderr apart.
  CommandRun Run(const std::string& args) {
    const fs::path out = dir_ / "out.txt", err = dir_ / "err.txt";
    const std::string cmd = "cd '" + (dir_ / "work").string() + "' && '" + kBinary + "' " + args +
                            " > '" + out.string() + "' 2> '" + err.string() + "' < /dev/null";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFile(out), ReadFile(err)};
  }
  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::string Quoted(const fs::path& p) const { return "'" + p.string() + "'"; }
  fs::path dir_;
};

// Quick invocations of every command that writes a result document.
struct CommandCase {
  std::string name, args;
};
const std::vector<CommandCase> kCommands = {
    {"certify", "--method obc --problem e1 --budget-seconds 3"},
    {"find-S", "--method obc --problem e2 --find-S --find-S-budget-seconds 6"},
    {"verify", "verify --problem e2 --samples 30 --seed 3"},
    {"simulate", "simulate --problem e1 --runs 2 --T 1 --delta 0.5"},
    {"reproduce", "reproduce --runs 1 --T 0.5"},
};

TEST_F(OutputCliTest, UnwritableJsonOrReportExits73BeforeTheComputation) {
  const fs::path missing = dir_ / "no-such-dir";
  fs::create_directories(dir_ / "x.md");  // a directory where the Markdown summary would go
  for (const CommandCase& c : kCommands) {
    for (const auto& [option, path] :
         std::vector<std::pair<std::string, fs::path>>{{"--json", missing / "r.json"},
                                                       {"--json", dir_},
                                                       {"--report", missing / "r.html"},
                                                       {"--report", dir_ / "x.html"}}) {
      const CommandRun r = Run(c.args + " " + option + " " + Quoted(path));
      EXPECT_EQ(r.exit_code, 73) << c.name << " " << option << " " << path << ": " << r.out
                                 << r.err;
      const std::string named =
          path.filename() == "x.html" ? (dir_ / "x.md").string() : path.string();
      EXPECT_NE(r.err.find("cannot create " + named), std::string::npos) << c.name << ": " << r.err;
      EXPECT_NE(r.err.find(option), std::string::npos) << c.name << ": " << r.err;
      // Found before the computation: nothing was computed or printed.
      EXPECT_EQ(r.out, "") << c.name << " " << option;
    }
  }
  const CommandRun e = Run("eval --problem e1 --x 0.5 --json " + Quoted(missing / "e.json"));
  EXPECT_EQ(e.exit_code, 73) << e.err;
  EXPECT_NE(e.err.find("cannot create " + (missing / "e.json").string()), std::string::npos)
      << e.err;
  const std::string fixture =
      std::string(FBV_SOURCE_DIR) + "/tests/reports/fixtures/certify_e1_certified.json";
  for (const fs::path& html : {missing / "r.html", dir_ / "x.html"}) {
    const CommandRun r = Run("report '" + fixture + "' -o " + Quoted(html));
    EXPECT_EQ(r.exit_code, 73) << html << ": " << r.err;
    EXPECT_NE(r.err.find("cannot create "), std::string::npos) << r.err;
  }
}

TEST_F(OutputCliTest, AnOutputThatWouldOverwriteAnotherIsAUsageError) {
  const fs::path same = dir_ / "same.html";
  CommandRun r =
      Run("--problem e1 --budget-seconds 3 --json " + Quoted(same) + " --report " + Quoted(same));
  EXPECT_EQ(r.exit_code, 64) << r.err;
  EXPECT_NE(r.err.find("one would overwrite the other"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  // report r.md -o r.html would write its Markdown summary over the result r.md.
  const std::string fixture =
      ReadFile(std::string(FBV_SOURCE_DIR) + "/tests/reports/fixtures/certify_e1_certified.json");
  const fs::path result = Write("r.md", fixture);
  r = Run("report " + Quoted(result) + " -o " + Quoted(dir_ / "r.html"));
  EXPECT_EQ(r.exit_code, 64) << r.err;
  EXPECT_EQ(ReadFile(result), fixture);
  r = Run("--problem e1 --report -");
  EXPECT_EQ(r.exit_code, 64) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "work" / "-"));
}

TEST_F(OutputCliTest, InvalidOptionValuesExit64NamingTheOption) {
  struct Bad {
    std::string args, option;
  };
  const Bad cases[] = {
      {"--problem e1 --find-S --find-S-budget-seconds inf", "--find-S-budget-seconds"},
      {"--problem e1 --find-S --find-S-budget-seconds -5", "--find-S-budget-seconds"},
      {"--problem e1 --find-S --find-S-budget-seconds nan", "--find-S-budget-seconds"},
      {"--problem e1 --budget-seconds -5", "--budget-seconds"},
      {"--problem e1 --budget-seconds nan", "--budget-seconds"},
      {"--problem e1 --tol nan", "--tol"},
      {"--problem e1 --tol 1", "--tol"},
      {"--problem e1 --margin -1", "--margin"},
      {"--problem e1 --S inf", "--S"},
      {"verify --problem e2 --delta -5", "--delta"},
      {"verify --problem e2 --delta nan", "--delta"},
      {"verify --problem e2 --r -1", "--r"},
      {"verify --problem e2 --alpha inf", "--alpha"},
      {"verify --problem e2 --ebar nan", "--ebar"},
      {"verify --problem e2 --qbar -1", "--qbar"},
      {"verify --problem e2 --chi nan", "--chi"},
      {"verify --problem e2 --S -1", "--S"},
      {"verify --problem e2 --s inf", "--s"},
      {"verify --problem e2 --samples -5", "--samples"},
      {"verify --problem e2 --seed -1", "--seed"},
      {"verify --problem e2 --budget-seconds inf", "--budget-seconds"},
      {"simulate --problem e1 --delta 0", "--delta"},
      {"simulate --problem e1 --delta nan", "--delta"},
      {"simulate --problem e1 --ebar -1", "--ebar"},
      {"simulate --problem e1 --qbar inf", "--qbar"},
      {"simulate --problem e1 --runs 0", "--runs"},
      {"simulate --problem e1 --runs -3", "--runs"},
      {"simulate --problem e1 --threads 0", "--threads"},
      {"simulate --problem e1 --S nan", "--S"},
      {"simulate --problem e1 --r -1", "--r"},
      {"simulate --problem e1 --alpha 0", "--alpha"},
      {"simulate --problem e1 --seed -1", "--seed"},
      {"reproduce --runs 0", "--runs"},
      {"reproduce --threads -1", "--threads"},
      {"reproduce --seed x", "--seed"},
  };
  for (const Bad& c : cases) {
    const CommandRun r = Run(c.args);
    EXPECT_EQ(r.exit_code, 64) << c.args << ": " << r.err;
    // The option's own name, followed by ':' or ' ' (so "--budget-seconds" does not count for
    // "--find-S-budget-seconds", nor "--s" for "--seed").
    const bool named = r.err.find(c.option + ":") != std::string::npos ||
                       r.err.find(c.option + " ") != std::string::npos;
    EXPECT_TRUE(named) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << c.args << ": " << r.err;
  }
}

TEST_F(OutputCliTest, SimulateRefusesAHorizonWithoutStepsOrWithTooManySteps) {
  // T = inf or 1e30 once ran zero steps and reported the initial state as the final one.
  for (const std::string& args :
       {"simulate --problem e1 --T inf", "simulate --problem e1 --T 1e30",
        "simulate --problem e1 --T 0.1 --delta 0.5", "simulate --problem e1 --T 1e9",
        "reproduce --T inf", "reproduce --T 1e30", "reproduce --T 0.1"}) {
    const CommandRun r = Run(args + " --runs 1");
    EXPECT_EQ(r.exit_code, 64) << args << ": " << r.out << r.err;
    EXPECT_NE(r.err.find("--T"), std::string::npos) << args << ": " << r.err;
  }
}

TEST_F(OutputCliTest, JsonDashWritesTheDocumentToStdoutOnEveryCommand) {
  std::vector<CommandCase> cases = kCommands;
  cases.push_back({"eval", "eval --problem e1 --x 0.5"});
  cases.push_back({"eval-box", "eval --problem e1 --box 0:1"});
  for (const CommandCase& c : cases) {
    const CommandRun r = Run(c.args + " --json -");
    EXPECT_LE(r.exit_code, 2) << c.name << ": " << r.err;
    nlohmann::json doc;
    ASSERT_NO_THROW(doc = nlohmann::json::parse(r.out)) << c.name << ": stdout is not JSON:\n"
                                                        << r.out;
    EXPECT_TRUE(doc.is_object()) << c.name;
    if (c.name.rfind("eval", 0) != 0) EXPECT_TRUE(doc.contains("command")) << c.name;
    EXPECT_FALSE(fs::exists(dir_ / "work" / "-")) << c.name << " created a file named '-'";
    // The readable text is not lost with --json - on the main job: it goes to stderr.
    if (c.name == "certify")
      EXPECT_NE(r.err.find("verdict: CERTIFIED"), std::string::npos) << r.err;
  }
  // --quiet with --json -: stdout is still exactly the document.
  const CommandRun q = Run("--method obc --problem e1 --budget-seconds 3 --quiet --json -");
  nlohmann::json quiet_doc;
  ASSERT_NO_THROW(quiet_doc = nlohmann::json::parse(q.out)) << q.out;
  EXPECT_EQ(quiet_doc["verdict"], "CERTIFIED");
  EXPECT_NE(q.err.find("CERTIFIED"), std::string::npos) << q.err;
}

TEST_F(OutputCliTest, FindSQuietStillPrintsSMax) {
  const CommandRun r = Run("--method obc --problem e2 --find-S --find-S-budget-seconds 6 --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("S_max = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CERTIFIED\n"), std::string::npos) << r.out;
}

// f = u with U = [0, 0]: f is identically 0, the Dini derivative of L is exactly 0 at every
// state and no input decreases L anywhere, so no certificate (which needs wbar > 0) exists.
TEST_F(OutputCliTest, ZeroInputBoxIsRefutedWithACounterexample) {
  const fs::path problem = Write("zero_input.yaml",
                                 "name: zero-input\n"
                                 "state: [x1, x2]\n"
                                 "input: [u]\n"
                                 "input_box: [[0, 0]]\n"
                                 "dynamics: [u, u]\n"
                                 "clf:\n"
                                 "  expression: x1^2 + x2^2\n"
                                 "defaults: {S: 1, s: 0.4, delta: 0.1}\n");
  for (const char* method : {"obc", "dia", "infc"}) {
    const fs::path json = dir_ / (std::string(method) + ".json");
    const CommandRun r = Run(std::string("--method ") + method + " --problem " + Quoted(problem) +
                             " --budget-seconds 3 --json " + Quoted(json));
    EXPECT_EQ(r.exit_code, 1) << method << ": " << r.out << r.err;
    const nlohmann::json doc = nlohmann::json::parse(ReadFile(json));
    EXPECT_EQ(doc["verdict"], "REFUTED") << method;
    ASSERT_TRUE(doc.contains("counterexample")) << method;
    const nlohmann::json& cex = doc["counterexample"];
    EXPECT_EQ(cex["min_dini"]["lo"].get<double>(), 0.0) << cex.dump();
    EXPECT_EQ(cex["min_dini"]["hi"].get<double>(), 0.0) << cex.dump();
    const double norm = cex["norm"].get<double>();
    // In the early search's annulus shat/2 <= |x| <= Sstar_lo: shat/2 = (s - s/8 - s/8)/2 = 0.15,
    // and Sstar = 1 for L = |x|^2 with S = 1.
    EXPECT_GE(norm, 0.15 * (1 - 1e-9)) << cex.dump();
    EXPECT_LE(norm, 1.0 + 1e-9) << cex.dump();
  }
}

}  // namespace

// `bounds-check report RESULT.json -o FILE.html`: exit codes and messages, run on the built binary.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int exit_code = -1;
  std::string err;
};

class ReportCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    binary_ = fs::path(FBV_BINARY_DIR) / "bin" / "bounds-check";
    if (!fs::exists(binary_)) GTEST_SKIP() << binary_ << " is not built";
    dir_ = fs::temp_directory_path() / ("fbv_report_cmd_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  CommandResult Report(const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd = "'" + binary_.string() + "' report " + args + " 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    std::ifstream f(err);
    std::stringstream s;
    s << f.rdbuf();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
  }
  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path binary_, dir_;
};

TEST_F(ReportCommandTest, RendersAFixtureToHtmlAndMarkdown) {
  const std::string fixture = std::string(FBV_SOURCE_DIR) + "/tests/reports/fixtures/certify_e1_certified.json";
  const CommandResult run = Report("'" + fixture + "' -o '" + (dir_ / "e1.html").string() + "'");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(fs::file_size(dir_ / "e1.html") > 10000);
  EXPECT_TRUE(fs::file_size(dir_ / "e1.md") > 1000);
}

TEST_F(ReportCommandTest, BadJsonExits65WithFileLineColumn) {
  const fs::path bad = Write("bad.json", "{\n  \"command\": \"certify\",\n  \"verdict\": CERT\n}\n");
  const CommandResult run = Report("'" + bad.string() + "' -o '" + (dir_ / "x.html").string() + "'");
  EXPECT_EQ(run.exit_code, 65);
  EXPECT_NE(run.err.find(bad.string() + ":3:14: invalid JSON: "), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.html"));
}

TEST_F(ReportCommandTest, MissingFileAndNonResultExit65) {
  EXPECT_EQ(Report("'" + (dir_ / "absent.json").string() + "'").exit_code, 65);
  const fs::path other = Write("other.json", "{\"verdict\": \"CERTIFIED\"}");
  const CommandResult run = Report("'" + other.string() + "'");
  EXPECT_EQ(run.exit_code, 65);
  EXPECT_NE(run.err.find("\"command\""), std::string::npos) << run.err;
}

TEST_F(ReportCommandTest, CraftedDocumentsAreValidatedAgainstTheSchemaBeforeRendering) {
  // Issue 11: a crafted result JSON was rendered as it came. Each edit breaks docs/result_schema.json.
  const std::string fixture = std::string(FBV_SOURCE_DIR) + "/tests/reports/fixtures/certify_e1_certified.json";
  std::ifstream in(fixture);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_NE(good.find("\"verdict\": \"CERTIFIED\""), std::string::npos);
  const auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) t.replace(pos, from.size(), to);
    return t;
  };
  const struct {
    std::string text, pointer;
  } cases[] = {
      {edit("\"verdict\": \"CERTIFIED\"", "\"verdict\": \"CERTIFIED<script>\""), "at /verdict: "},
      {edit("\"verdict\": \"CERTIFIED\"", "\"verdict\": 0"), "at /verdict: "},
      {edit("\"schema_version\": 1", "\"schema_version\": [1]"), "at /schema_version: expected type"},
      {edit("\"quantities\": {", "\"quantities_gone\": {"), "at / (the document): missing required key \"quantities\""},
      {edit("\"provenance\": {", "\"provenance\": 7, \"unused\": {"), "at /provenance: expected type \"object\", got number"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path bad = Write("crafted" + std::to_string(k) + ".json", c.text);
    const fs::path out = dir_ / ("crafted" + std::to_string(k++) + ".html");
    const CommandResult run = Report("'" + bad.string() + "' -o '" + out.string() + "'");
    EXPECT_EQ(run.exit_code, 65) << run.err;
    EXPECT_NE(run.err.find(bad.string() + ": the result document does not follow docs/result_schema.json"), std::string::npos)
        << run.err;
    EXPECT_NE(run.err.find(c.pointer), std::string::npos) << c.pointer << "\n" << run.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(ReportCommandTest, MissingArgumentIsAUsageError) {
  EXPECT_EQ(Report("").exit_code, 64);
}

}  // namespace

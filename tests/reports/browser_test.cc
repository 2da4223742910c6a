// Renders reports in a real browser (headless Chromium): each page must load without a console
// message (our reports have no scripts, so any console line is an error such as a blocked
// external load), the browser's DOM must hold the verdict, the tables and the SVG plots, and the
// screenshot must be a non-blank PNG of the requested size.
//
// Skipped when Chromium is not installed (Debian: apt-get install -y --no-install-recommends
// chromium). FBV_CHROMIUM=/path/to/chrome selects another binary. Screenshots and DOM dumps are
// kept in <build>/test_output/reports/ for inspection.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "reports/report.h"
#include "tests/reports/report_test_utilities.h"

namespace fbv::reports {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::Count;

constexpr int kWidth = 1200;
constexpr int kHeight = 3000;

std::string FindChromium() {
  if (const char* env = std::getenv("FBV_CHROMIUM"); env && *env) return env;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable"}) {
    std::size_t start = 0;
    while (start <= dirs.size()) {
      const std::size_t end = std::min(dirs.find(':', start), dirs.size());
      const fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
      start = end + 1;
    }
  }
  return "";
}

struct BrowserRun {
  int status = -1;
  std::string dom;
  std::vector<std::string> console;  // console lines from the log
  std::string log;
};

class BrowserTest : public ::testing::Test {
 protected:
  void SetUp() override {
    chromium_ = FindChromium();
    if (chromium_.empty()) {
      GTEST_SKIP() << "Chromium is not installed, so the browser test is skipped. Install it with "
                      "`apt-get install -y --no-install-recommends chromium` (or set FBV_CHROMIUM).";
    }
    out_dir_ = fs::path(FBV_BINARY_DIR) / "test_output" / "reports";
    fs::create_directories(out_dir_);
  }

  /// Opens `html_path` headless; writes the DOM dump and (when png is given) a screenshot.
  BrowserRun Open(const fs::path& html_path, const fs::path& png = {}) {
    char profile_template[] = "/tmp/fbv_chromium_XXXXXX";
    const char* profile = ::mkdtemp(profile_template);
    EXPECT_NE(profile, nullptr);
    const fs::path dom = html_path.string() + ".dom.html";
    const fs::path log = html_path.string() + ".log";
    std::string cmd = "timeout 180 '" + chromium_ +
                      "' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                      "--disable-background-networking --disable-component-update --disable-sync "
                      "--hide-scrollbars --enable-logging=stderr --v=0 --user-data-dir=" +
                      std::string(profile) + " --window-size=" + std::to_string(kWidth) + "," +
                      std::to_string(kHeight);
    if (!png.empty()) cmd += " --screenshot='" + png.string() + "'";
    cmd += " --dump-dom 'file://" + fs::absolute(html_path).string() + "' > '" + dom.string() +
           "' 2> '" + log.string() + "'";
    BrowserRun run;
    run.status = std::system(cmd.c_str());
    run.dom = test::ReadText(dom.string());
    run.log = test::ReadText(log.string());
    std::size_t start = 0;
    while (start < run.log.size()) {
      const std::size_t end = std::min(run.log.find('\n', start), run.log.size());
      const std::string line = run.log.substr(start, end - start);
      if (line.find(":CONSOLE") != std::string::npos || line.find("Uncaught") != std::string::npos) {
        run.console.push_back(line);
      }
      start = end + 1;
    }
    fs::remove_all(profile);
    return run;
  }

  fs::path Write(const std::string& name, const std::string& html) {
    const fs::path p = out_dir_ / name;
    std::ofstream(p, std::ios::binary) << html;
    return p;
  }

  /// Every element the report writes is in the browser's DOM (nothing re-parented away).
  void ExpectSameStructure(const std::string& html, const std::string& dom) {
    for (const char* tag : {"<section", "<table", "<svg", "<polyline", "<circle", "<polygon"}) {
      EXPECT_EQ(Count(dom, tag), Count(html, tag)) << tag;
    }
  }

  static void ExpectPng(const fs::path& png) {
    const std::string bytes = test::ReadText(png.string());
    ASSERT_GE(bytes.size(), 24u) << png;
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    auto be32 = [&](std::size_t at) {
      return (static_cast<unsigned char>(bytes[at]) << 24) | (static_cast<unsigned char>(bytes[at + 1]) << 16) |
             (static_cast<unsigned char>(bytes[at + 2]) << 8) | static_cast<unsigned char>(bytes[at + 3]);
    };
    EXPECT_EQ(be32(16), static_cast<unsigned>(kWidth));
    EXPECT_EQ(be32(20), static_cast<unsigned>(kHeight));
    // A blank page of this size compresses to a few kB; text, tables and plots make it larger.
    EXPECT_GT(bytes.size(), 40000u) << png;
  }

  std::string chromium_;
  fs::path out_dir_;
};

std::string Lines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += l + "\n";
  return s;
}

TEST_F(BrowserTest, DetectsABlockedExternalLoad) {
  // Negative control: proves that the console scan below can fail on this Chromium.
  const fs::path page = Write("external_load.html",
                              "<!DOCTYPE html><html><head><meta charset=\"utf-8\"/><meta "
                              "http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'\"/>"
                              "</head><body><p>x</p><img src=\"http://127.0.0.1:9/x.png\"/></body></html>");
  const BrowserRun run = Open(page);
  EXPECT_EQ(run.status, 0) << run.log;
  EXPECT_FALSE(run.console.empty()) << "no console message for a blocked load; log:\n" << run.log;
}

TEST_F(BrowserTest, CertifiedReportLoadsCleanlyWithVerdictTablesAndPlots) {
  const std::string html = RenderHtml(test::LoadFixture("certify_e1_certified.json"));
  const fs::path png = out_dir_ / "certify_e1.png";
  const BrowserRun run = Open(Write("certify_e1.html", html), png);
  ASSERT_EQ(run.status, 0) << run.log;
  EXPECT_EQ(Lines(run.console), "");
  EXPECT_NE(run.dom.find("<span class=\"verdict\">CERTIFIED</span>"), std::string::npos);
  for (const char* id : {"problem", "verdict", "quantities", "table1", "radii", "decay", "provenance"}) {
    EXPECT_NE(run.dom.find(std::string("<section id=\"") + id + "\">"), std::string::npos) << id;
  }
  EXPECT_NE(run.dom.find("<table class=\"data quantities\">"), std::string::npos);
  EXPECT_NE(run.dom.find("<table class=\"data table1\">"), std::string::npos);
  EXPECT_NE(run.dom.find("id=\"radii-svg\""), std::string::npos);
  EXPECT_NE(run.dom.find("id=\"decay-svg\""), std::string::npos);
  ExpectSameStructure(html, run.dom);
  ExpectPng(png);
}

TEST_F(BrowserTest, RefutedReportWithChecksSimulationAndReproductionLoadsCleanly) {
  // One document with every section (keeps the number of browser starts small).
  json doc = test::LoadFixture("certify_e2_refuted.json");
  for (const auto& [name, keys] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"verify_endi.json", {"checks"}},
           {"simulate_endi.json", {"M", "D", "runs", "seconds_per_run", "curves"}},
           {"reproduce_endi.json", {"cells", "table2", "claims"}}}) {
    const json part = test::LoadFixture(name);
    for (const auto& k : keys) doc[k] = part[k];
  }
  const std::string html = RenderHtml(doc);
  const fs::path png = out_dir_ / "everything.png";
  const BrowserRun run = Open(Write("everything.html", html), png);
  ASSERT_EQ(run.status, 0) << run.log;
  EXPECT_EQ(Lines(run.console), "");
  EXPECT_NE(run.dom.find("<span class=\"verdict\">REFUTED</span>"), std::string::npos);
  for (const char* id : {"decay", "checks", "simulation", "reproduction"}) {
    EXPECT_NE(run.dom.find(std::string("<section id=\"") + id + "\">"), std::string::npos) << id;
  }
  EXPECT_NE(run.dom.find(">counterexample</text>"), std::string::npos);
  EXPECT_NE(run.dom.find("id=\"sim-1-svg\""), std::string::npos);
  EXPECT_NE(run.dom.find("id=\"repro-1-svg\""), std::string::npos);
  EXPECT_EQ(Count(run.dom, "<table class=\"data repro\">"), 4);
  ExpectSameStructure(html, run.dom);
  ExpectPng(png);
}

}  // namespace
}  // namespace fbv::reports

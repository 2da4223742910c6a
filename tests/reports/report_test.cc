// Tests of the HTML report and the Markdown summary (reports/report.h) on the fixture documents.
#include "reports/report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include "bounds/errors.h"
#include "clf/registry.h"
#include "reports/html_format.h"
#include "tests/reports/report_test_utilities.h"

namespace fbv::reports {
namespace {

using nlohmann::json;
using test::Count;
using test::FixtureNames;
using test::IsWellFormed;
using test::LoadFixture;

/// The text of the section with the given id ("" when absent).
std::string SectionText(const std::string& html, const std::string& id) {
  const auto start = html.find("<section id=\"" + id + "\">");
  if (start == std::string::npos) return "";
  return html.substr(start, html.find("</section>", start) - start);
}

TEST(ReportTest, EveryFixtureRendersDeterministicWellFormedSelfContainedHtml) {
  for (const auto& name : FixtureNames()) {
    SCOPED_TRACE(name);
    const json doc = LoadFixture(name);
    const std::string html = RenderHtml(doc);
    EXPECT_EQ(html, RenderHtml(doc));  // same bytes twice
    EXPECT_EQ(RenderMarkdown(doc), RenderMarkdown(doc));
    EXPECT_TRUE(IsWellFormed(html));
    // Self-contained: no scripts, no external resources; the only URL is the SVG namespace.
    EXPECT_EQ(html.find("<script"), std::string::npos);
    EXPECT_EQ(html.find("<link"), std::string::npos);
    EXPECT_EQ(html.find("@import"), std::string::npos);
    EXPECT_EQ(html.find(" src="), std::string::npos);
    std::string without_ns = html;
    for (auto p = without_ns.find("http://www.w3.org/2000/svg"); p != std::string::npos;
         p = without_ns.find("http://www.w3.org/2000/svg")) {
      without_ns.erase(p, 26);
    }
    EXPECT_EQ(without_ns.find("http:"), std::string::npos);
    EXPECT_EQ(without_ns.find("https:"), std::string::npos);
    EXPECT_NE(html.find("Content-Security-Policy"), std::string::npos);
    EXPECT_NE(html.find("<section id=\"provenance\">"), std::string::npos);
  }
}

TEST(ReportTest, CertifiedReportHasTheSectionsInReaderOrder) {
  const std::string html = RenderHtml(LoadFixture("certify_e1_certified.json"));
  std::size_t last = 0;
  for (const char* id : {"problem", "verdict", "quantities", "table1", "radii", "decay", "provenance"}) {
    const auto at = html.find(std::string("<section id=\"") + id + "\">");
    ASSERT_NE(at, std::string::npos) << id;
    EXPECT_GT(at, last) << id;
    last = at;
  }
  EXPECT_EQ(html.find("<section id=\"checks\">"), std::string::npos);
  EXPECT_EQ(html.find("<section id=\"simulation\">"), std::string::npos);
  EXPECT_EQ(html.find("<section id=\"other\">"), std::string::npos);
}

TEST(ReportTest, CertifiedBannerAndOutwardRoundedQuantities) {
  const std::string html = RenderHtml(LoadFixture("certify_e1_certified.json"));
  EXPECT_NE(html.find("<div class=\"banner ok\"><span class=\"verdict\">CERTIFIED</span>"), std::string::npos);
  const std::string q = SectionText(html, "quantities");
  // LipL in [2, 2.0000000000000004], upper side: the hi end is printed rounded up.
  EXPECT_NE(q.find("[2, 2.00001]"), std::string::npos);
  EXPECT_NE(q.find("Lip<sub>L</sub> ≤ <span class=\"num\" title=\"2.0000000000000004\">2.00001</span>"),
            std::string::npos);
  // wbar lo = 0.14999999999999997 (the double below 0.15), lower side: printed rounded down.
  EXPECT_NE(q.find("w&#772; ≥ <span class=\"num\" title=\"0.14999999999999997\">0.149999</span>"),
            std::string::npos);
  // lhat encloses 0.09 by its neighbours: [0.089999..., 0.0900001].
  EXPECT_NE(q.find("[0.0899999, 0.0900001]"), std::string::npos);
  EXPECT_NE(q.find("<td>upper</td>"), std::string::npos);
  EXPECT_NE(q.find("(0.075)"), std::string::npos);  // witness of wbar
}

TEST(ReportTest, Table1ShowsPrintedAndProvableWithErrata) {
  const std::string t = SectionText(RenderHtml(LoadFixture("certify_e1_certified.json")), "table1");
  ASSERT_FALSE(t.empty());
  EXPECT_NE(t.find("as printed (seed, not certified)"), std::string::npos);
  // OBC ē: seed 0.001875 beside the provable 0.0009375 (docs/theory.md section 8, E1), with E11. Both
  // doubles lie just below the decimals, so the limits print rounded down to 0.00187499...
  EXPECT_NE(t.find("title=\"0.001875\">0.00187499"), std::string::npos);
  EXPECT_NE(t.find("title=\"0.0009375\">0.000937499"), std::string::npos);
  EXPECT_NE(t.find("<a href=\"#erratum-E11\">E11</a>"), std::string::npos);
  EXPECT_NE(t.find("<tr id=\"erratum-E11\" class=\"referenced\">"), std::string::npos);
  // The seed's combined q̄ formula is negative in E1 (E12): flagged, never shown as admissible.
  EXPECT_NE(t.find("-0.0375</span> <span class=\"bad-text\">(negative: no admissible value)"), std::string::npos);
  EXPECT_NE(t.find("no certified (r, δ)"), std::string::npos);
  EXPECT_NE(t.find("q&#772; ≤ "), std::string::npos);
}

TEST(ReportTest, RadiiAndDecayPlotsUseTheDocumentsNumbers) {
  const std::string html = RenderHtml(LoadFixture("certify_e1_certified.json"));
  const std::string radii = SectionText(html, "radii");
  EXPECT_NE(radii.find("id=\"radii-svg\""), std::string::npos);
  EXPECT_EQ(Count(radii, "class=\"radius\""), 6);  // S, S*, R_c, s, ŝ, s*
  EXPECT_EQ(Count(radii, "class=\"annulus\""), 1);
  EXPECT_NE(radii.find("s* = [0.149999, 0.150001]"), std::string::npos);
  const std::string decay = SectionText(html, "decay");
  EXPECT_NE(decay.find("id=\"decay-svg\""), std::string::npos);
  EXPECT_EQ(Count(decay, "<circle"), 60 + 1);  // 60 samples + the legend marker
  EXPECT_NE(decay.find("certified w̄ ≥ 0.149999"), std::string::npos);
  EXPECT_NE(decay.find("60 sampled states"), std::string::npos);
  EXPECT_NE(decay.find("smallest sampled w = 0.15"), std::string::npos);
}

TEST(ReportTest, RefutedReportShowsTheCounterexample) {
  const std::string html = RenderHtml(LoadFixture("certify_e2_refuted.json"));
  EXPECT_NE(html.find("<div class=\"banner bad\"><span class=\"verdict\">REFUTED</span>"), std::string::npos);
  const std::string decay = SectionText(html, "decay");
  EXPECT_NE(decay.find(">counterexample</text>"), std::string::npos);  // legend entry
  EXPECT_NE(decay.find("<h3>Counterexample</h3>"), std::string::npos);
  EXPECT_NE(decay.find("Lemma 1"), std::string::npos);
  EXPECT_GE(Count(decay, "stroke-width=\"2\""), 2);  // the cross marker's two strokes
}

TEST(ReportTest, PartialDocumentRendersWhatIsPresent) {
  const std::string html = RenderHtml(LoadFixture("certify_endi_partial.json"));
  EXPECT_NE(html.find("banner warn"), std::string::npos);
  EXPECT_NE(html.find("box-limit: 1000000 boxes"), std::string::npos);
  for (const char* absent : {"table1", "decay", "checks", "simulation", "reproduction"}) {
    EXPECT_EQ(html.find(std::string("<section id=\"") + absent + "\">"), std::string::npos) << absent;
  }
  const std::string q = SectionText(html, "quantities");
  EXPECT_NE(q.find("[2.8, inf]"), std::string::npos);
  EXPECT_NE(q.find("<tr class=\"bad-row\">"), std::string::npos);  // LipL = [nan, nan]
  EXPECT_NE(html.find("The document carries no provenance section."), std::string::npos);
}

TEST(ReportTest, VerifySimulateReproduceSections) {
  const std::string v = RenderHtml(LoadFixture("verify_endi.json"));
  const std::string checks = SectionText(v, "checks");
  EXPECT_EQ(Count(checks, "<tr class="), 6);
  EXPECT_EQ(Count(checks, "<tr class=\"warn-row\">"), 1);  // the seed's L3-P2 claim
  EXPECT_NE(checks.find("paper claim violated"), std::string::npos);
  EXPECT_EQ(v.find("<section id=\"verdict\">"), std::string::npos);  // no verdict in the document

  const std::string s = RenderHtml(LoadFixture("simulate_endi.json"));
  const std::string sim = SectionText(s, "simulation");
  EXPECT_NE(sim.find("id=\"sim-1-svg\""), std::string::npos);
  EXPECT_EQ(Count(sim, "class=\"band\""), 1);
  EXPECT_NE(sim.find("δ = 0.5, ē = 0.1, q̄ = 0.01"), std::string::npos);  // from the parameters
  EXPECT_NE(sim.find("title=\"0.2231\">0.2231"), std::string::npos);     // M
  EXPECT_NE(sim.find("<summary>Runs (20)</summary>"), std::string::npos);

  const std::string r = RenderHtml(LoadFixture("reproduce_endi.json"));
  const std::string rep = SectionText(r, "reproduction");
  // (obc, dia) x (M, D) under the documented setup, plus (dia) x (M, D) under the fitted one.
  EXPECT_EQ(Count(rep, "<table class=\"data repro\">"), 6);
  // Every table names the setup that produced it.
  EXPECT_NE(rep.find("Setup <b>documented</b> (<code>random/T20/norm-of-mean/final/ball</code>)"), std::string::npos);
  EXPECT_NE(rep.find("Setup <b>fitted</b> (<code>fixed/T20/norm-of-mean/final/ball</code>)"), std::string::npos);
  EXPECT_NE(rep.find("Fit of the candidate setups"), std::string::npos);
  EXPECT_EQ(r.find("<section id=\"other\">"), std::string::npos);  // setup and fit rendered, not dumped
  EXPECT_NE(rep.find("<caption>obc, M, δ = 0.5</caption>"), std::string::npos);
  // Paper value for OBC, δ = 0.5, ē = 1, q̄ = 1 (Table 3): M = 1.0067.
  EXPECT_NE(rep.find("<span class=\"paper\"><span class=\"num\" title=\"1.0067\">1.0067</span>"), std::string::npos);
  EXPECT_NE(rep.find("Table 2"), std::string::npos);
  EXPECT_NE(rep.find("Claims of the paper"), std::string::npos);
  // Figures 4/5 from the cells' curves: one plot for (obc, 0.5) with a line and a band per cell.
  const std::string fig = rep.substr(rep.find("id=\"repro-1-svg\""));
  EXPECT_EQ(Count(fig.substr(0, fig.find("</svg>")), "class=\"band\""), 16);
  EXPECT_EQ(rep.find("id=\"repro-2-svg\""), std::string::npos);  // the dia cell has no curves
}

TEST(ReportTest, ProvenanceListsVersionCommitCommandLineAndPhases) {
  const std::string p = SectionText(RenderHtml(LoadFixture("certify_e1_certified.json")), "provenance");
  for (const char* text : {"tool_version", "0.1.0", "f99cd98a1b2c",
                           "bounds-check --method obc --problem e1 --json e1.json --report e1.html",
                           "max_boxes", "GCC 12.2.0", "wbar", "0.0457", "schema_version"}) {
    EXPECT_NE(p.find(text), std::string::npos) << text;
  }
}

TEST(ReportTest, EscapesEveryStringFromTheDocument) {
  json doc = LoadFixture("certify_e1_certified.json");
  const std::string evil = "<script>alert(\"x\")</script>&'";
  doc["problem"]["name"] = evil;
  doc["problem"]["description"] = evil;
  doc["reason"] = evil;
  doc["verdict"] = evil;
  doc["parameters"]["method"] = evil;
  doc["quantities"][evil] = {{"lo", 1}, {"hi", 2}, {"rigorous_side", evil}, {"witness", evil}};
  doc["errata"].push_back({{"id", evil}, {"issue", evil}});
  doc["bounds"][evil] = {{"paper", {{evil, {{"value", 1}, {"formula", evil}, {"errata", {evil}}}}}}};
  doc["provenance"][evil] = evil;
  doc[evil] = {{evil, evil}};
  doc["curves"] = {{{"method", evil}, {"t", {0, 1}}, {"mean_norm", {1, 0.5}}, {"std_norm", {0.1, 0.1}}}};
  doc["checks"] = {{{"name", evil}, {"version", evil}, {"violations", 1}}};
  doc["cells"] = {{{"method", evil}, {"delta", evil}, {"ebar", 0}, {"qbar", 0}, {"M", evil}}};
  const std::string html = RenderHtml(doc);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt;&amp;&#39;"), std::string::npos);
  EXPECT_TRUE(IsWellFormed(html));
  const std::string md = RenderMarkdown(doc);
  EXPECT_EQ(md.find("<script"), std::string::npos);
  EXPECT_NE(md.find("&lt;script&gt;"), std::string::npos);
}

TEST(ReportTest, NeverCrashesOnMissingOrMistypedKeys) {
  for (const json& doc : {json(nullptr), json(42), json::array(), json::object(), json{{"command", 5}},
                          json{{"quantities", json::array()}}, json{{"problem", "endi"}},
                          json{{"curves", {{{"t", {0, 1, 2}}, {"mean_norm", {1}}, {"std_norm", "x"}}}}},
                          json{{"cells", {1, "a", nullptr, json::object()}}},
                          json{{"decay_samples", {{{"norm", "nan"}, {"w", nullptr}}}}, {"counterexample", 3}}}) {
    SCOPED_TRACE(doc.dump());
    std::string html, md;
    EXPECT_NO_THROW(html = RenderHtml(doc));
    EXPECT_NO_THROW(md = RenderMarkdown(doc));
    EXPECT_TRUE(IsWellFormed(html));
  }
  // Systematic: every value of every fixture replaced in turn by each of five wrong types.
  const json wrong[] = {nullptr, 7, "text", json::array(), json::object()};
  for (const auto& name : FixtureNames()) {
    const json doc = LoadFixture(name);
    const json flat = doc.flatten();
    int mutations = 0;
    for (auto it = flat.begin(); it != flat.end(); ++it) {
      // Mutate every leaf and each of its parents (the pointer's prefixes).
      std::string ptr = it.key();
      // Long arrays: mutating the first elements covers the code paths; skip the rest.
      if (std::regex_search(ptr, std::regex("/([4-9]|[1-9][0-9]+)(/|$)"))) continue;
      while (!ptr.empty() && mutations < 1500) {
        for (const json& w : wrong) {
          json m = doc;
          m[json::json_pointer(ptr)] = w;
          ASSERT_NO_THROW(RenderHtml(m)) << name << " " << ptr << " = " << w.dump();
          ASSERT_NO_THROW(RenderMarkdown(m)) << name << " " << ptr << " = " << w.dump();
          ++mutations;
        }
        ptr = ptr.substr(0, ptr.rfind('/'));
      }
    }
    EXPECT_GT(mutations, 50) << name;
  }
}

// Issue 11 item 8: the report says which budget stopped each search and whether the clock
// stopped any (then the numbers depend on the machine).
TEST(ReportTest, SaysWhichBudgetStoppedEachSearch) {
  json doc = LoadFixture("certify_e1_boxes_real.json");
  std::string q = SectionText(RenderHtml(doc), "quantities");
  EXPECT_NE(q.find("stopped by converged"), std::string::npos);
  EXPECT_NE(q.find("Budget: 100000 boxes per search, no wall clock (boxes). No search was stopped by the clock"),
            std::string::npos) << q;
  EXPECT_NE(RenderMarkdown(doc).find("| stopped by |"), std::string::npos);
  doc["quantities"]["Lhat"]["stopped_by"] = "seconds";
  doc["budget"]["stopped_by_seconds"] = json::array({"Lhat", "counterexample search"});
  doc["budget"]["reproducible"] = false;
  q = SectionText(RenderHtml(doc), "quantities");
  EXPECT_NE(q.find("stopped by seconds"), std::string::npos);
  EXPECT_NE(q.find("The clock stopped: Lhat, counterexample search; these numbers depend on the machine"),
            std::string::npos) << q;
  EXPECT_NE(RenderMarkdown(doc).find("The clock stopped: Lhat"), std::string::npos);
}

TEST(ReportTest, RealCertifyOutputRendersItsIntervalBounds) {
  // A document written by the certify command (intervals {lo, hi} for inputs and Table 1).
  const std::string html = RenderHtml(LoadFixture("certify_e1_real.json"));
  EXPECT_NE(html.find("<span class=\"verdict\">CERTIFIED</span>"), std::string::npos);
  const std::string q = SectionText(html, "quantities");
  // wbar = [0.1498114585876465, 0.149853515625], lower side: lo printed rounded down.
  EXPECT_NE(q.find(">0.149811</span>"), std::string::npos);
  EXPECT_NE(q.find("<h3>Findings</h3>"), std::string::npos);
  const std::string t = SectionText(html, "table1");
  // OBC provable ē = [5.352026715228399e-05, 5.352026715228401e-05], an upper limit: the lower
  // end, rounded down.
  EXPECT_NE(t.find("&#275; ≤ <span class=\"num\" title=\"5.352026715228399e-05\">0.0000535202</span>"),
            std::string::npos);
  EXPECT_NE(t.find("Parameters of this certificate"), std::string::npos);
  EXPECT_NE(t.find("<details><summary>Other errata of the seed"), std::string::npos);
  EXPECT_NE(SectionText(html, "problem").find("S = <span class=\"num\" title=\"[1, 1]\">1</span></td>"),
            std::string::npos);
}

TEST(ReportTest, InventsNoNumbers) {
  // A document with no numbers yields a summary and a report body with no digits.
  const json doc = {{"command", "certify"}, {"verdict", "INCONCLUSIVE"}, {"reason", "nan"},
                    {"problem", {{"name", "endi"}}}};
  const std::string md = RenderMarkdown(doc);
  EXPECT_FALSE(std::regex_search(md, std::regex("[0-9]"))) << md;
  std::string html = RenderHtml(doc);
  html = html.substr(html.find("<main>"));
  html = std::regex_replace(html, std::regex("<[^>]*>"), "");  // text only
  EXPECT_FALSE(std::regex_search(html, std::regex("[0-9]"))) << html;
}

TEST(MarkdownTest, SummaryHasVerdictQuantitiesTable1AndProvenance) {
  const std::string md = RenderMarkdown(LoadFixture("certify_e1_certified.json"));
  EXPECT_EQ(md.rfind("# bounds-check report: certify / e1 / obc\n", 0), 0u);
  EXPECT_NE(md.find("**Verdict: CERTIFIED** — every quantity enclosed"), std::string::npos);
  EXPECT_NE(md.find("| Lip\\_L | \\[2, 2.00001\\] | ≤ 2.00001 | upper | (1) |"), std::string::npos);
  EXPECT_NE(md.find("| w̄ | \\[0.149999, 0.150001\\] | ≥ 0.149999 | lower | (0.075) |"), std::string::npos);
  EXPECT_NE(md.find("| obc | ē | ≤ 0.00187499 = δw̄/(4Lip\\_L(1+δLip\\_f)) | ≤ 0.000937499 = δw̄/(4Lip\\_L(2+δLip\\_f)) | — |"),
            std::string::npos);
  EXPECT_NE(md.find("(negative: no admissible value)"), std::string::npos);
  EXPECT_NE(md.find("- **E12** location: combined OBC q̄"), std::string::npos);
  EXPECT_NE(md.find("- git\\_commit: f99cd98a1b2c"), std::string::npos);
  EXPECT_NE(md.find("- phases\\[2\\].name: LipL"), std::string::npos);
  EXPECT_NE(md.find("60 sampled states"), std::string::npos);
}

TEST(MarkdownTest, ReproductionAndChecksTables) {
  const std::string r = RenderMarkdown(LoadFixture("reproduce_endi.json"));
  EXPECT_NE(r.find("| method | δ | ē | q̄ | M | paper M | D | paper D |"), std::string::npos);
  EXPECT_NE(r.find("| dia | 0.5 | 0 | 0 | 0.3902 | 0.4106 | 0.1844 | 0.2012 |"), std::string::npos);
  EXPECT_NE(r.find("Setup **documented** (`random/T20/norm-of-mean/final/ball`)"), std::string::npos);
  EXPECT_NE(r.find("Setup **fitted** (`fixed/T20/norm-of-mean/final/ball`)"), std::string::npos);
  EXPECT_NE(r.find("| dia | 0.25 | 0 | 0 | 0.3311 | 0.3847 | 0 | 0.0436 |"), std::string::npos);
  const std::string v = RenderMarkdown(LoadFixture("verify_endi.json"));
  EXPECT_NE(v.find("| L3-P2 | paper | 2000 | 37 | -0.0031 |"), std::string::npos);
}

TEST(ReportFilesTest, WritesHtmlAndMarkdownBesideIt) {
  EXPECT_EQ(MarkdownPathFor("out/report.html"), "out/report.md");
  EXPECT_EQ(MarkdownPathFor("a.b/report"), "a.b/report.md");
  EXPECT_EQ(MarkdownPathFor("report"), "report.md");
  EXPECT_EQ(MarkdownPathFor("dir/.hidden"), "dir/.hidden.md");
  const auto dir = std::filesystem::temp_directory_path() / ("fbv_report_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const json doc = LoadFixture("certify_e1_certified.json");
  const std::string html_path = (dir / "e1.html").string();
  WriteReportFiles(doc, html_path);
  EXPECT_EQ(test::ReadText(html_path), RenderHtml(doc));
  EXPECT_EQ(test::ReadText((dir / "e1.md").string()), RenderMarkdown(doc));
  EXPECT_THROW(WriteReportFiles(doc, (dir / "missing" / "x.html").string()), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(ReportFilesTest, AddsDecaySamplesOfABuiltinProblem) {
  // The real e1 result has no decay samples; e1 is built in (x' = u, L = x^2), where the exact
  // decay rate is w(x) = 2|x| (docs/theory.md section 8).
  json doc = LoadFixture("certify_e1_real.json");
  ASSERT_FALSE(doc.contains("decay_samples"));
  const json before = doc;
  AddDecaySamples(doc, *clf::MakeProblem("e1"), 50);
  const json& samples = doc["decay_samples"];
  ASSERT_EQ(samples.size(), 50u);
  const double inner = before["quantities"]["sstar"]["lo"].get<double>() / 2;
  const double outer = before["parameters"]["Rc"].get<double>();
  for (const json& p : samples) {
    const double norm = p["norm"], w = p["w"];
    EXPECT_GE(norm, inner);
    EXPECT_LE(norm, outer);
    EXPECT_NEAR(w, 2 * norm, 1e-9) << norm;
  }
  json again = before;
  AddDecaySamples(again, *clf::MakeProblem("e1"), 50);
  EXPECT_EQ(again, doc);  // deterministic
  // WriteReportFiles adds them for built-ins, so the decay plot appears.
  const auto dir = std::filesystem::temp_directory_path() / ("fbv_decay_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  WriteReportFiles(before, (dir / "e1.html").string());
  const std::string html = test::ReadText((dir / "e1.html").string());
  EXPECT_NE(html.find("computed by the report writer at 300 states"), std::string::npos);
  EXPECT_GE(Count(SectionText(html, "decay"), "<circle"), 300);
  std::filesystem::remove_all(dir);
}

TEST(ReportFilesTest, ReadResultFileReportsBadJsonWithLineAndColumn) {
  const auto dir = std::filesystem::temp_directory_path() / ("fbv_read_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  };
  const std::string bad = write("bad.json", "{\n  \"command\": \"certify\",\n  \"verdict\": CERT\n}\n");
  try {
    ReadResultFile(bad);
    ADD_FAILURE() << "no exception";
  } catch (const bounds::InputError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("bad\\.json:3:14: invalid JSON: ")))
        << e.what();
    EXPECT_EQ(e.line(), 3);
  }
  EXPECT_THROW(ReadResultFile(write("array.json", "[1, 2]")), bounds::InputError);
  EXPECT_THROW(ReadResultFile(write("nocmd.json", "{\"verdict\": \"CERTIFIED\"}")), bounds::InputError);
  EXPECT_THROW(ReadResultFile((dir / "absent.json").string()), bounds::InputError);
  EXPECT_EQ(ReadResultFile(test::FixturePath("verify_endi.json"))["command"], "verify");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fbv::reports

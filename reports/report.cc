#include "reports/report.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <cmath>
#include <random>

#include "bounds/errors.h"
#include "bounds/problem.h"
#include "clf/registry.h"
#include "verify/controllers.h"
#include "reports/html_format.h"
#include "reports/html_sections.h"
#include "reports/result_schema.h"

namespace fbv::reports {

using nlohmann::json;

namespace {

// No external resources of any kind: the policy makes the browser refuse (and log) any load, so
// the browser test catches a report that would reach the network.
constexpr const char* kContentSecurityPolicy =
    "default-src 'none'; style-src 'unsafe-inline'; img-src data:; base-uri 'none'; form-action 'none'";

constexpr const char* kStyle = R"css(
body { font-family: sans-serif; max-width: 1100px; margin: 1.5em auto; padding: 0 1em; color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 1.6em; }
nav.toc { font-size: 0.9em; margin: 0.5em 0 1em; }
nav.toc a { margin-right: 0.9em; }
.subtitle { color: #555; margin-top: 0; }
.banner { padding: 0.8em 1.2em; border-radius: 6px; margin: 1em 0; font-size: 1.1em; border: 2px solid; }
.banner .verdict { font-weight: bold; font-size: 1.5em; margin-right: 1em; letter-spacing: 0.05em; }
.banner.ok { background: #e5f5e5; border-color: #2e7d32; color: #1b5e20; }
.banner.bad { background: #fde7e7; border-color: #c62828; color: #8e0000; }
.banner.warn { background: #fff5dd; border-color: #e0a000; color: #6d4c00; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; overflow-wrap: break-word; word-break: normal; hyphens: manual; }
thead th { white-space: nowrap; }
.verdict, .verdict-word, td.verdict { white-space: nowrap; }
.table-scroll { overflow-x: auto; }
thead th { background: #f0f0f0; }
table.kv th { background: #f7f7f7; font-weight: normal; color: #444; white-space: nowrap; }
table.kv table.kv { margin: 0; }
caption { text-align: left; font-weight: bold; padding: 0.2em 0; }
.formula, .formula-block { font-family: "DejaVu Serif", serif; }
.formula-block { background: #f8f8fb; border-left: 3px solid #99b; padding: 0.4em 0.8em; margin: 0.5em 0; }
.num { font-variant-numeric: tabular-nums; white-space: nowrap; }
.paper { color: #7a5a00; }
.note, .caption { color: #555; font-size: 0.9em; }
.bad-text { color: #c62828; }
tr.bad-row td { background: #fde7e7; }
tr.warn-row td { background: #fff5dd; }
tr.ok-row td:last-child { color: #2e7d32; }
tr.referenced td:first-child { font-weight: bold; }
.errata-ref { font-size: 0.85em; color: #555; }
.small-multiples { display: flex; flex-wrap: wrap; gap: 8px; }
svg { display: block; margin: 0.5em 0; max-width: 100%; height: auto; }
.small-multiples svg { display: inline-block; margin: 0; }
footer { margin-top: 2em; color: #777; font-size: 0.85em; }
@media print { nav.toc { display: none; } section { break-inside: avoid-page; } }
)css";

std::string TitleOf(const json& doc) {
  std::string title = "bounds-check report";
  if (!doc.is_object()) return title;
  std::vector<std::string> parts;
  if (auto c = FindString(doc, "command")) parts.push_back(*c);
  if (const std::string p = ProblemName(doc); !p.empty()) parts.push_back(p);
  const std::string m = MethodOf(doc);
  if (!m.empty()) parts.push_back(m);
  std::string joined;
  for (const auto& p : parts) joined += (joined.empty() ? "" : " / ") + p;
  return joined.empty() ? title : title + ": " + joined;
}

}  // namespace

std::string RenderHtml(const json& result) {
  static const json kEmpty = json::object();
  const json& doc = result.is_object() ? result : kEmpty;
  const std::string title = TitleOf(doc);

  struct Part {
    std::string id, name, html;
  };
  std::vector<Part> parts = {
      {"problem", "Problem", HtmlProblemSection(doc)},
      {"verdict", "Verdict", HtmlVerdictSection(doc)},
      {"constructions", "Constructions", HtmlConstructionsSection(doc)},
      {"quantities", "Quantities", HtmlQuantitiesSection(doc)},
      {"table1", "Table 1", HtmlTable1Section(doc)},
      {"radii", "Radii", HtmlRadiiSection(doc)},
      {"decay", "Decay margin", HtmlDecaySection(doc)},
      {"checks", "Lemma checks", HtmlChecksSection(doc)},
      {"simulation", "Simulation", HtmlSimulationSection(doc)},
      {"reproduction", "Reproduction", HtmlReproductionSection(doc)},
      {"provenance", "Provenance", HtmlProvenanceSection(doc)},
      {"other", "Other data", HtmlOtherSection(doc)},
  };

  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n";
  out += std::string("<meta http-equiv=\"Content-Security-Policy\" content=\"") +
         kContentSecurityPolicy + "\"/>\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n";
  out += "<meta name=\"generator\" content=\"bounds-check\"/>\n";
  out += "<title>" + EscapeHtml(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  out += "<header>\n<h1>" + EscapeHtml(title) + "</h1>\n";
  out += "<p class=\"subtitle\">Sample-and-hold stabilization bounds (Schmidt, Osinenko, Streif, "
         "\"Some remarks on robustness of sample-and-hold stabilization\").</p>\n";
  if (!result.is_object()) {
    out += "<p class=\"bad-text\">The result is not a JSON object; nothing to render.</p>\n";
  }
  out += "<nav class=\"toc\">";
  for (const auto& p : parts) {
    if (!p.html.empty()) out += "<a href=\"#" + p.id + "\">" + p.name + "</a>";
  }
  out += "</nav>\n</header>\n<main>\n";
  for (const auto& p : parts) out += p.html;
  out += "</main>\n<footer>Generated by bounds-check from the result document shown in the "
         "Provenance section; the JSON result holds every number exactly.</footer>\n";
  out += "</body>\n</html>\n";
  return out;
}

std::string MarkdownPathFor(const std::string& html_path) {
  const auto slash = html_path.find_last_of('/');
  const auto dot = html_path.rfind('.');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash + 1);
  return (has_ext ? html_path.substr(0, dot) : html_path) + ".md";
}

json ReadResultFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw bounds::InputError(path + ": cannot open the result file");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  const std::string text = buffer.str();
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the character where parsing failed.
    int line = 1, col = 1;
    const std::size_t end = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string message = e.what();
    const auto colon = message.find(": ", message.find("parse error"));
    if (colon != std::string::npos) message = message.substr(colon + 2);
    throw bounds::InputError(path, line, col, "invalid JSON: " + message);
  }
  if (!doc.is_object()) {
    throw bounds::InputError(path + ": a result document must be a JSON object, got " +
                             std::string(doc.type_name()));
  }
  if (!doc.contains("command") || !doc["command"].is_string()) {
    throw bounds::InputError(path + ": not a bounds-check result: the string key \"command\" "
                             "(certify, verify, simulate or reproduce) is missing");
  }
  const std::vector<SchemaViolation> violations = ValidateAgainstSchema(doc, ResultSchema());
  if (!violations.empty()) {
    std::string message = path + ": the result document does not follow docs/result_schema.json:";
    constexpr std::size_t kShown = 8;
    for (std::size_t i = 0; i < violations.size() && i < kShown; ++i)
      message += "\n  at " + (violations[i].pointer.empty() ? std::string("/ (the document)") : violations[i].pointer) +
                 ": " + violations[i].message;
    if (violations.size() > kShown) message += "\n  (" + std::to_string(violations.size() - kShown) + " more)";
    throw bounds::InputError(message);
  }
  return doc;
}

void AddDecaySamples(json& doc, const bounds::Problem& problem, int count) {
  if (!doc.is_object() || doc.contains("decay_samples") || count <= 0) return;
  const auto sstar_lo = FindNumber(doc, "quantities.sstar.lo");
  std::optional<double> outer = FindNumber(doc, "parameters.Rc");
  if (!outer) outer = FindNumber(doc, "quantities.Rc.hi");
  if (!outer) outer = FindNumber(doc, "quantities.Sstar.hi");
  if (!sstar_lo || !outer || !std::isfinite(*sstar_lo) || !std::isfinite(*outer)) return;
  const double inner = *sstar_lo / 2;
  if (!(inner > 0) || !(*outer > inner)) return;
  const int n = problem.n();
  std::mt19937_64 rng(1);  // the engine's output sequence is fixed by the standard
  auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  json samples = json::array();
  for (int k = 0; k < count; ++k) {
    bounds::Vec x(n);
    for (int i = 0; i < n; i += 2) {  // Box-Muller, two normals per pair of uniforms
      const double r = std::sqrt(-2 * std::log(uniform())), a = 2 * M_PI * uniform();
      x[i] = r * std::cos(a);
      if (i + 1 < n) x[i + 1] = r * std::sin(a);
    }
    const double norm = inner + (*outer - inner) * (k + 0.5) / count;
    x *= norm / x.norm();
    try {
      const double w = verify::PointwiseDecay(problem, x, nullptr);
      if (std::isfinite(w)) samples.push_back({{"norm", norm}, {"w", w}});
    } catch (const std::exception&) {
      // A state the model cannot evaluate is left out of the illustration.
    }
  }
  doc["decay_samples"] = samples;
  doc["decay_samples_note"] = "w(x) = −min over u of D_{f(x,u)}L(x) computed by the report writer at " +
                              std::to_string(count) + " states, radii evenly spaced, random directions";
}

void WriteReportFiles(const json& result, const std::string& html_path) {
  const std::string md_path = MarkdownPathFor(html_path);
  if (md_path == html_path) throw bounds::UsageError("report path " + html_path + " ends in .md");
  auto write = [](const std::string& path, const std::string& text) {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (!file) throw bounds::OutputError("cannot create " + path);
    file << text;
    file.close();
    if (!file) throw bounds::OutputError("cannot write " + path);
  };
  const json* doc = &result;
  json with_samples;
  const auto name = FindString(result, "problem.name");
  if (FindString(result, "command") == "certify" && !result.contains("decay_samples") && name) {
    const auto builtins = clf::BuiltinProblemNames();
    if (std::find(builtins.begin(), builtins.end(), *name) != builtins.end()) {
      with_samples = result;
      AddDecaySamples(with_samples, *clf::MakeProblem(*name));
      doc = &with_samples;
    }
  }
  write(html_path, RenderHtml(*doc));
  write(md_path, RenderMarkdown(*doc));
}

}  // namespace fbv::reports

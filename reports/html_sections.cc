#include "reports/html_sections.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "bounds/method.h"
#include "bounds/quantity_table.h"
#include "reports/html_format.h"
#include "reports/svg_plot.h"
#include "reports/svg_radii.h"

namespace fbv::reports {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxTableRows = 200;
constexpr int kMaxDepth = 6;


std::string Section(const std::string& id, const std::string& title, const std::string& body) {
  return "<section id=\"" + id + "\">\n<h2>" + title + "</h2>\n" + body + "</section>\n";
}

/// A number with its exact value as a tooltip.
std::string NumberHtml(double x, Rounding rounding) {
  return "<span class=\"num\" title=\"" + EscapeHtml(FormatLossless(x)) + "\">" +
         EscapeHtml(FormatRounded(x, rounding)) + "</span>";
}

/// An interval object {lo, hi} as outward-rounded text with the exact ends as a tooltip.
std::string EnclosureHtml(const json& v) {
  const auto [lo, hi] = EnclosureEnds(v);
  const std::string exact = "[" + (lo ? FormatLossless(*lo) : std::string("?")) + ", " +
                            (hi ? FormatLossless(*hi) : std::string("?")) + "]";
  return "<span class=\"num\" title=\"" + EscapeHtml(exact) + "\">" + EscapeHtml(FormatScalar(v)) + "</span>";
}

/// A JSON scalar for a table cell (numbers to nearest, with exact tooltip).
std::string CellHtml(const json& v) {
  if (v.is_number_float()) return NumberHtml(v.get<double>(), Rounding::kNearest);
  if (IsEnclosure(v)) return EnclosureHtml(v);
  if (v.is_primitive()) return EscapeHtml(FormatScalar(v));
  if (v.is_array() && !v.empty() && v.size() <= 64 &&
      std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_primitive(); })) {
    std::string exact;  // a short vector (a witness state): rounded, exact values as the tooltip
    for (const json& e : v) exact += (exact.empty() ? "" : ", ") + (e.is_number_float() ? FormatLossless(e.get<double>()) : FormatScalar(e));
    return "<span class=\"num\" title=\"(" + EscapeHtml(exact) + ")\">" + EscapeHtml(FormatScalar(v)) + "</span>";
  }
  return HtmlJsonValue(v, 1);
}

/// The first number found at any of `paths` (a number, or the `end` of an interval object).
std::optional<double> FirstNumber(const json& doc, std::initializer_list<const char*> paths,
                                  const char* end = "hi") {
  for (const char* p : paths) {
    const json* v = Find(doc, p);
    if (!v) continue;
    if (auto x = AsNumber(*v)) return x;
    if (v->is_object() && v->contains(end)) {
      if (auto x = AsNumber((*v)[end])) return x;
    }
  }
  return std::nullopt;
}

/// Columns of an array of objects: `preferred` first (when present), then the rest sorted.
std::vector<std::string> Columns(const json& rows, const std::vector<std::string>& preferred) {
  std::set<std::string> present;
  for (const json& r : rows) {
    if (!r.is_object()) continue;
    for (auto it = r.begin(); it != r.end(); ++it) present.insert(it.key());
  }
  std::vector<std::string> cols;
  for (const auto& p : preferred) {
    if (present.erase(p)) cols.push_back(p);
  }
  cols.insert(cols.end(), present.begin(), present.end());
  return cols;
}

std::string TableOfObjects(const json& rows, const std::vector<std::string>& preferred,
                           const std::string& css_class = "data") {
  const auto cols = Columns(rows, preferred);
  std::string out = "<table class=\"" + css_class + "\">\n<thead><tr>";
  for (const auto& c : cols) out += "<th>" + EscapeHtml(c) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  std::size_t n = 0;
  for (const json& r : rows) {
    if (++n > kMaxTableRows) break;
    out += "<tr>";
    for (const auto& c : cols) {
      const json* v = r.is_object() && r.contains(c) ? &r.at(c) : nullptr;
      out += "<td>" + (v ? CellHtml(*v) : std::string("—")) + "</td>";
    }
    out += "</tr>\n";
  }
  out += "</tbody></table>\n";
  if (rows.size() > kMaxTableRows) {
    out += "<p class=\"note\">" + std::to_string(rows.size() - kMaxTableRows) +
           " more rows are in the JSON document.</p>\n";
  }
  return out;
}

/// Key/value table of an object, `preferred` keys first.
std::string KeyValueTable(const json& obj, const std::vector<std::string>& preferred, int depth) {
  std::vector<std::string> keys;
  for (const auto& p : preferred) {
    if (obj.contains(p)) keys.push_back(p);
  }
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (std::find(preferred.begin(), preferred.end(), it.key()) == preferred.end()) {
      keys.push_back(it.key());
    }
  }
  std::string out = "<table class=\"kv\">\n";
  for (const auto& k : keys) {
    out += "<tr><th>" + EscapeHtml(k) + "</th><td>" + HtmlJsonValue(obj.at(k), depth + 1) +
           "</td></tr>\n";
  }
  return out + "</table>\n";
}

std::optional<double> Lo(const json& q) { return EnclosureEnds(q).first; }
std::optional<double> Hi(const json& q) { return EnclosureEnds(q).second; }

/// A representative value of an enclosure for pictures: the midpoint, or the one end present.
std::optional<double> Representative(const json& q) {
  if (auto v = AsNumber(q)) return v;
  const auto lo = Lo(q), hi = Hi(q);
  if (lo && hi && std::isfinite(*lo) && std::isfinite(*hi)) return 0.5 * (*lo + *hi);
  return lo ? lo : hi;
}

/// "[lo, hi]", a bare number, or "—".
std::string EnclosureText(const json* q) {
  if (q == nullptr) return "—";
  if (auto v = AsNumber(*q)) return FormatRounded(*v, Rounding::kNearest);
  if (!Lo(*q) && !Hi(*q)) return "—";
  return FormatEnclosure(Lo(*q), Hi(*q));
}

std::string VerdictClass(const std::string& verdict) {
  if (verdict == "CERTIFIED" || verdict == "PASS" || verdict == "PASSED") return "ok";
  if (verdict == "REFUTED" || verdict == "FAIL" || verdict == "FAILED") return "bad";
  return "warn";
}

/// How a Table-1 number is read: "upper-limit" (admissible values are <= it: its lower end is
/// certified, printed rounded down), "lower-limit" (>=: upper end, rounded up) or "value" (an
/// upper bound of a derived number: upper end, rounded up).
std::string BoundKind(const std::string& key, const json* entry, const json* row) {
  for (const json* j : {row, entry}) {
    if (j && j->is_object()) {
      if (auto k = FindString(*j, "kind")) return *k;
      if (auto side = FindString(*j, "side")) return *side == "lower" ? "lower-limit" : "upper-limit";
    }
  }
  const bool lower = key.size() > 4 && key.compare(key.size() - 4, 4, "_min") == 0;
  return lower ? "lower-limit" : "upper-limit";
}

/// The number a Table-1 entry certifies (or states, for the paper column) and its rounding.
std::optional<std::pair<double, Rounding>> BoundNumber(const json& entry, const std::string& kind) {
  const bool upper_limit = kind != "lower-limit" && kind != "value";
  if (auto v = AsNumber(entry)) return std::make_pair(*v, upper_limit ? Rounding::kDown : Rounding::kUp);
  if (!entry.is_object()) return std::nullopt;
  for (const char* k : {"value", "bound"}) {
    if (entry.contains(k)) {
      if (auto v = AsNumber(entry[k])) return std::make_pair(*v, upper_limit ? Rounding::kDown : Rounding::kUp);
    }
  }
  const auto [lo, hi] = EnclosureEnds(entry);
  if (upper_limit && lo) return std::make_pair(*lo, Rounding::kDown);
  if (!upper_limit && hi) return std::make_pair(*hi, Rounding::kUp);
  return std::nullopt;
}

std::string ErrataLinks(const json& errata, std::set<std::string>* refs) {
  std::vector<std::string> ids;
  if (errata.is_array()) {
    for (const json& e : errata) ids.push_back(FormatScalar(e));
  } else if (!errata.is_null()) {
    ids.push_back(FormatScalar(errata));
  }
  std::string out;
  for (const auto& id : ids) {
    if (refs) refs->insert(id);
    out += (out.empty() ? "" : ", ") + std::string("<a href=\"#erratum-") + EscapeHtml(id) + "\">" +
           EscapeHtml(id) + "</a>";
  }
  return out;
}

/// One cell of Table 1: "ē ≤ 0.0009375" with formula, note and errata references.
std::string BoundCell(const std::string& key, const json* entry, const std::string& kind,
                      std::set<std::string>* errata_refs) {
  if (entry == nullptr) return "—";
  if (entry->is_null()) return "<span class=\"note\">not defined</span>";
  if (entry->is_string() && !AsNumber(*entry)) return EscapeHtml(entry->get<std::string>());
  std::string base = key;
  for (const std::string suffix : {"_min", "_max"}) {
    if (base.size() > suffix.size() && base.compare(base.size() - suffix.size(), suffix.size(), suffix) == 0) {
      base.resize(base.size() - suffix.size());
    }
  }
  const std::string sym = HtmlSymbol(base);
  std::string out;
  if (const auto number = BoundNumber(*entry, kind)) {
    const auto [value, rounding] = *number;
    const char* rel = kind == "lower-limit" ? " ≥ " : " ≤ ";
    out += sym + rel + NumberHtml(value, rounding);
    if (kind == "upper-limit" && value < 0) {
      out += " <span class=\"bad-text\">(negative: no admissible value)</span>";
    }
  } else if (entry->is_object() && (entry->contains("lo") || entry->contains("hi"))) {
    out += sym + ": <span class=\"bad-text\">not finite</span>";
  }
  if (entry->is_object()) {
    if (auto f = FindString(*entry, "formula")) out += "<div class=\"formula\">" + EscapeHtml(*f) + "</div>";
    if (const json* note = Find(*entry, "note")) out += "<div class=\"note\">" + EscapeHtml(FormatScalar(*note)) + "</div>";
    if (const json* errata = Find(*entry, "errata")) {
      out += "<div class=\"errata-ref\">errata: " + ErrataLinks(*errata, errata_refs) + "</div>";
    }
  }
  return out.empty() ? EscapeHtml(FormatScalar(*entry)) : out;
}

std::vector<double> Numbers(const json* array) {
  std::vector<double> out;
  if (array == nullptr || !array->is_array()) return out;
  for (const json& v : *array) {
    auto x = AsNumber(v);
    out.push_back(x ? *x : NAN);
  }
  return out;
}

const json* FirstOf(const json& obj, std::initializer_list<const char*> keys) {
  if (!obj.is_object()) return nullptr;
  for (const char* k : keys) {
    if (obj.contains(k)) return &obj.at(k);
  }
  return nullptr;
}

/// True when every drawable value is positive and they span more than two decades.
bool WantsLogAxis(const std::vector<double>& values) {
  double lo = INFINITY, hi = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    if (v <= 0) return false;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return hi > 0 && hi / lo > 100.0;
}

std::string CurveLabel(const json& c, const std::string& fallback) {
  std::string label;
  auto add = [&](const char* key, const char* name) {
    if (c.is_object() && c.contains(key)) {
      label += (label.empty() ? "" : ", ") + std::string(name) + " = " + FormatScalar(c[key]);
    }
  };
  add("method", "method");
  add("delta", "δ");
  add("ebar", "ē");
  add("qbar", "q̄");
  if (c.is_object() && c.contains("label") && c["label"].is_string()) label = c["label"].get<std::string>();
  return label.empty() ? fallback : label;
}

/// The method's name in words.
std::string MethodTitle(bounds::Method m) {
  switch (m) {
    case bounds::Method::kDia: return "Dini aiming (DiA)";
    case bounds::Method::kInfc: return "inf-convolution (InfC)";
    case bounds::Method::kObc: break;
  }
  return "optimization-based control (OBC)";
}

/// The method's control law (docs/theory.md 3.2-3.4).
std::string ControlLaw(bounds::Method m) {
  switch (m) {
    case bounds::Method::kDia:
      return "z* ∈ argmin over ‖z − x‖ = r of L(z);   κ(x) ∈ argmin over u ∈ U of ⟨f(x, u), x − z*⟩";
    case bounds::Method::kInfc:
      return "y_α(x) ∈ arginf over y of L(y) + ‖y − x‖²/(2α²);   ζ_α = (x − y_α)/α²;   "
             "κ(x) ∈ arginf over u ∈ U of ⟨ζ_α, f(y_α, u)⟩";
    case bounds::Method::kObc: break;
  }
  return "κ(x) ∈ argmin over u ∈ U of L(x + δ f(x, u))   (Euler prediction)";
}

}  // namespace

const std::set<std::string>& RenderedTopLevelKeys() {
  static const std::set<std::string> keys = {
      "command", "schema_version", "verdict", "reason", "problem", "parameters", "method",
      "quantities", "bounds", "errata", "decay_samples", "counterexample", "checks", "M", "D",
      "seconds_per_run", "runs", "curves", "cells", "table2", "claims", "provenance", "certified",
      "findings", "problems", "find_S", "constants", "summary", "decay_samples_note", "wall_seconds",
      "threads", "integrator", "budget", "setup", "fit", "certificates", "construction", "chosen",
      "schema_minor"};
  return keys;
}

std::string HtmlSymbol(const std::string& key) {
  static const std::map<std::string, std::string> symbols = {
      {"ebar", "&#275;"}, {"qbar", "q&#772;"}, {"ehat", "e&#770;"},
      {"qhat", "q&#770;"}, {"delta", "δ"}, {"alpha", "α"}, {"beta", "β"},
      {"chi", "χ"}, {"nu", "ν"}, {"mu", "μ"}, {"r", "r"}, {"S", "S"}, {"s", "s"},
      {"Rc", "R<sub>c</sub>"}, {"R_c", "R<sub>c</sub>"}, {"Nsteps", "N<sub>T</sub>"},
      {"NT", "N<sub>T</sub>"}, {"T1", "T<sub>1</sub>"}, {"rho_m", "ρ<sub>m</sub>"}};
  if (const bounds::QuantityInfo* q = bounds::FindQuantityInfo(key)) return std::string(q->html);
  const auto it = symbols.find(key);
  return it == symbols.end() ? EscapeHtml(key) : it->second;
}

std::string TextSymbol(const std::string& key) {
  static const std::map<std::string, std::string> symbols = {
      {"ebar", "ē"}, {"qbar", "q̄"}, {"ehat", "ê"}, {"qhat", "q̂"}, {"delta", "δ"},
      {"alpha", "α"}, {"beta", "β"}, {"chi", "χ"}, {"nu", "ν"}, {"mu", "μ"}, {"Rc", "R_c"},
      {"Nsteps", "N_T"}, {"NT", "N_T"}};
  if (const bounds::QuantityInfo* q = bounds::FindQuantityInfo(key)) return std::string(q->symbol);
  const auto it = symbols.find(key);
  return it == symbols.end() ? key : it->second;
}

std::string QuantityDefinition(const std::string& key) {
  // The pipeline's quantities from bounds/quantity_table.h; the derived radius Rc here.
  if (const bounds::QuantityInfo* q = bounds::FindQuantityInfo(key)) return std::string(q->definition);
  static const std::map<std::string, std::string> defs = {
      {"Rc", "S* (or S_reach) + ρ_m: radius of the ball carrying the constants"}};
  const auto it = defs.find(key);
  return it == defs.end() ? "" : it->second;
}

std::string ProblemName(const json& doc) {
  if (auto p = FindString(doc, "problem")) return *p;
  return FindString(doc, "problem.name").value_or("");
}

std::string MethodOf(const json& doc) {
  if (auto m = FindString(doc, "method")) return *m;
  if (auto m = FindString(doc, "parameters.method")) return *m;
  return "";
}

std::string HtmlJsonValue(const json& value, int depth) {
  if (value.is_number_float()) {
    return "<span class=\"num\">" + EscapeHtml(FormatLossless(value.get<double>())) + "</span>";
  }
  if (value.is_primitive()) return EscapeHtml(FormatScalar(value));
  if (IsEnclosure(value)) return EnclosureHtml(value);
  if (depth > kMaxDepth) return "<code>" + EscapeHtml(value.dump()) + "</code>";
  if (value.is_array()) {
    if (value.empty()) return "(empty)";
    const bool objects = std::all_of(value.begin(), value.end(), [](const json& e) { return e.is_object(); });
    if (objects) return TableOfObjects(value, {"name", "id"});
    const bool scalars = std::all_of(value.begin(), value.end(), [](const json& e) { return e.is_primitive(); });
    if (scalars) {
      std::string out = "(";
      std::size_t n = 0;
      for (const json& e : value) {
        if (n == 64) {
          out += ", … " + std::to_string(value.size() - n) + " more";
          break;
        }
        out += (n++ ? ", " : "") + HtmlJsonValue(e, depth + 1);
      }
      return out + ")";
    }
    std::string out = "<ol>";
    std::size_t n = 0;
    for (const json& e : value) {
      if (++n > kMaxTableRows) break;
      out += "<li>" + HtmlJsonValue(e, depth + 1) + "</li>";
    }
    return out + "</ol>";
  }
  if (value.empty()) return "(empty)";
  return KeyValueTable(value, {}, depth);
}

std::string HtmlProblemSection(const json& doc) {
  const json* problem = Find(doc, "problem");
  const json* params = Find(doc, "parameters");
  const std::string method = MethodOf(doc);
  if (!problem && !params && method.empty()) return "";
  std::string body;
  if (problem && problem->is_string()) {
    body += "<p>Problem <b class=\"problem-name\">" + EscapeHtml(problem->get<std::string>()) + "</b>.</p>\n";
  }
  if (problem && problem->is_object()) {
    std::string name = FindString(*problem, "name").value_or("");
    if (!name.empty()) body += "<p>Problem <b class=\"problem-name\">" + EscapeHtml(name) + "</b>";
    if (auto n = FindNumber(*problem, "n")) body += ", n = " + FormatApprox(*n);
    if (auto m = FindNumber(*problem, "m")) body += ", m = " + FormatApprox(*m);
    if (!name.empty()) body += ".</p>\n";
    if (auto d = FindString(*problem, "description")) {
      body += "<div class=\"formula-block\">";
      std::size_t start = 0;
      while (start <= d->size()) {
        const std::size_t end = std::min(d->find('\n', start), d->size());
        body += "<div class=\"formula\">" + EscapeHtml(d->substr(start, end - start)) + "</div>";
        start = end + 1;
      }
      body += "</div>\n";
    }
    body += "<table class=\"kv formulas\">\n";
    if (const json* U = Find(*problem, "U")) {
      const std::string box = FormatBox(*U);
      body += "<tr><th>input set</th><td class=\"formula\">U = " + EscapeHtml(box) + "</td></tr>\n";
    }
    for (const auto& [key, what] : {std::pair<const char*, const char*>{"S", "starting radius"}, {"s", "target radius"}}) {
      const json* v = Find(*problem, key);
      if (!v || !(AsNumber(*v) || IsEnclosure(*v))) continue;
      body += std::string("<tr><th>") + what + "</th><td class=\"formula\">" + key + " = " +
              (AsNumber(*v) ? EscapeHtml(FormatLossless(*AsNumber(*v))) : EnclosureHtml(*v)) + "</td></tr>\n";
    }
    body += "</table>\n";
    json rest = json::object();
    for (auto it = problem->begin(); it != problem->end(); ++it) {
      static const std::set<std::string> shown = {"name", "description", "n", "m", "U", "S", "s"};
      if (!shown.count(it.key())) rest[it.key()] = it.value();
    }
    if (!rest.empty()) body += KeyValueTable(rest, {}, 1);
  }
  if (!method.empty()) {
    // The document's method string is parsed once here (the edge); the rest switches on Method.
    const std::optional<bounds::Method> m = bounds::ParseMethod(method);
    body += "<p>Method: <b class=\"method\">" + EscapeHtml(m ? MethodTitle(*m) : method) + "</b>.</p>\n";
    body += "<div class=\"formula-block\">";
    body += "<div class=\"formula\">ẋ = f(x, u_k) + q(t),  u_k = κ(x̂(kδ)) held on [kδ, (k+1)δ),  "
            "x̂ = x + e,  ‖e‖ ≤ ē,  ‖q‖ ≤ q̄</div>";
    if (m) body += "<div class=\"formula\">" + EscapeHtml(ControlLaw(*m)) + "</div>";
    body += "</div>\n";
  }
  if (params && params->is_object() && !params->empty()) {
    body += "<h3>Parameters</h3>\n<table class=\"data params\"><thead><tr><th>parameter</th>"
            "<th>symbol</th><th>value</th></tr></thead><tbody>\n";
    for (auto it = params->begin(); it != params->end(); ++it) {
      if (it.key() == "method") continue;
      body += "<tr><td>" + EscapeHtml(it.key()) + "</td><td class=\"formula\">" +
              HtmlSymbol(it.key()) + "</td><td>" + HtmlJsonValue(it.value(), 1) + "</td></tr>\n";
    }
    body += "</tbody></table>\n";
  }
  return Section("problem", "Problem", body);
}

std::string HtmlVerdictSection(const json& doc) {
  const auto verdict = FindString(doc, "verdict");
  const json* reason = Find(doc, "reason");
  if (!verdict && !reason) return "";
  const std::string v = verdict.value_or("NO VERDICT");
  std::string body = "<div class=\"banner " + VerdictClass(v) + "\"><span class=\"verdict\">" +
                     EscapeHtml(v) + "</span>";
  if (reason) body += "<span class=\"reason\">" + EscapeHtml(FormatScalar(*reason)) + "</span>";
  body += "</div>\n";
  if (!verdict) body += "<p class=\"note\">The document carries no verdict.</p>\n";
  if (const json* fs = Find(doc, "find_S"); fs && fs->is_object()) {
    body += "<h3>Largest certified starting radius (--find-S)</h3>\n" +
            KeyValueTable(*fs, {"S_max", "reason", "message", "quantities_at", "seconds", "trials"}, 1);
  }
  return "<section id=\"verdict\">\n" + body + "</section>\n";
}

std::string HtmlConstructionsSection(const json& doc) {
  const json* certs = Find(doc, "certificates");
  if (!certs || !certs->is_array() || certs->empty()) return "";
  const auto chosen = FindString(doc, "chosen");
  std::string body = "<p>Each construction turns the same problem and options into a claim of practical "
                     "stability; its certified δ, ē, q̄ are admissible below their lower ends (rounded down). "
                     "Asked for: <code>" + EscapeHtml(FindString(doc, "construction").value_or("?")) + "</code>";
  if (chosen) body += "; the verdict is that of <code>" + EscapeHtml(*chosen) + "</code>";
  body += ".</p>\n";
  // The side-by-side table: the region's parts as columns of their own.
  json rows = json::array();
  for (const json& c : *certs) {
    if (!c.is_object()) continue;
    json row = json::object();
    for (const char* k : {"construction", "verdict", "reason", "method", "delta", "ebar", "qbar", "seconds"})
      if (c.contains(k)) row[k] = c[k];
    if (const json* g = Find(c, "region"); g && g->is_object())
      for (auto it = g->begin(); it != g->end(); ++it) row["region " + it.key()] = it.value();
    rows.push_back(row);
  }
  body += TableOfObjects(rows, {"construction", "verdict", "reason", "method", "delta", "ebar", "qbar",
                                "region S", "region s", "region c", "region ell", "seconds"});
  for (const json& c : *certs) {
    if (!c.is_object()) continue;
    const std::string id = FindString(c, "construction").value_or("?");
    body += "<h3>" + EscapeHtml(id) + (chosen && *chosen == id ? " (decides the verdict)" : "") + "</h3>\n";
    if (auto title = FindString(c, "title"); title && !title->empty()) body += "<p>" + EscapeHtml(*title) + "</p>\n";
    json rest = json::object();
    for (auto it = c.begin(); it != c.end(); ++it)
      if (!rows.empty() && it.key() != "title" && it.key() != "quantities" && it.key() != "findings" &&
          it.key() != "region" && !rows[0].contains(it.key()))
        rest[it.key()] = it.value();
    body += KeyValueTable(rest, {"controller", "counterexample", "budget"}, 1);
    if (const json* q = Find(c, "quantities"); q && q->is_object() && !q->empty()) {
      json qrows = json::array();
      for (auto it = q->begin(); it != q->end(); ++it) {
        json r = {{"quantity", it.key()}};
        for (const char* k : {"lo", "hi", "rigorous_side", "stop", "boxes"})
          if (it.value().is_object() && it.value().contains(k)) r[k] = it.value()[k];
        qrows.push_back(r);
      }
      body += "<h4>Quantities</h4>\n" + TableOfObjects(qrows, {"quantity", "lo", "hi", "rigorous_side", "stop", "boxes"});
    }
    if (const json* f = Find(c, "findings"); f && f->is_array()) {
      json failing = json::array();
      for (const json& x : *f)
        if (x.is_object() && FindString(x, "verdict").value_or("") != "CERTIFIED") failing.push_back(x);
      body += "<p>" + std::to_string(f->size()) + " findings, " + std::to_string(failing.size()) +
              " not certified" + (failing.empty() ? "." : ":") + "</p>\n";
      if (!failing.empty()) body += TableOfObjects(failing, {"check", "verdict", "reason", "detail"});
    }
  }
  return Section("constructions", "Constructions", body);
}

std::string BudgetSentence(const json& doc) {
  const json* b = Find(doc, "budget");
  if (!b || !b->is_object()) return "";
  std::string text = "Budget: ";
  if (const json* boxes = Find(*b, "max_boxes_per_search")) text += FormatScalar(*boxes) + " boxes per search, ";
  const auto seconds = FindNumber(*b, "seconds");
  text += seconds ? FormatApprox(*seconds, 3) + " s of wall clock" : std::string("no wall clock");
  if (auto mode = FindString(*b, "mode")) text += " (" + *mode + ")";
  const json* clock = Find(*b, "stopped_by_seconds");
  std::string names;
  if (clock && clock->is_array())
    for (const json& n : *clock) names += (names.empty() ? "" : ", ") + FormatScalar(n);
  const json* reproducible = Find(*b, "reproducible");
  if (!names.empty()) {
    text += ". The clock stopped: " + names + "; these numbers depend on the machine (use --max-boxes).";
  } else if (reproducible && reproducible->is_boolean() && reproducible->get<bool>()) {
    text += ". No search was stopped by the clock: the same options give the same numbers on every machine.";
  } else {
    text += ".";
  }
  return text;
}

std::string HtmlQuantitiesSection(const json& doc) {
  const json* q = Find(doc, "quantities");
  const json* findings = Find(doc, "findings");
  const json* problems = Find(doc, "problems");
  const bool have_q = q && q->is_object() && !q->empty();
  const bool have_f = findings && findings->is_array() && !findings->empty();
  const bool have_p = problems && problems->is_array() && !problems->empty();
  if (!have_q && !have_f && !have_p) return "";
  std::string body;
  if (have_q) {
    std::vector<std::string> keys;
    for (const bounds::QuantityInfo& info : bounds::QuantityTable()) {
      const std::string k(info.id);
      if (q->contains(k)) keys.push_back(k);
    }
    for (auto it = q->begin(); it != q->end(); ++it) {
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) keys.push_back(it.key());
    }
    bool any_search = false;
    for (const auto& k : keys) {
      const json& e = (*q)[k];
      any_search |= e.is_object() && (e.contains("boxes") || e.contains("stop") || e.contains("note"));
    }
    body += "<p>Enclosures are outward-rounded interval results: the lower end is printed rounded "
            "down and the upper end rounded up (hover for the exact doubles; \"?\" marks an end "
            "that is not finite). The <i>certified</i> column states what the rigorous side "
            "proves; rows in red are not certified.</p>\n"
            "<table class=\"data quantities\"><thead><tr><th>quantity</th><th>definition</th>"
            "<th>enclosure</th><th>certified</th><th>rigorous side</th><th>witness</th>";
    if (any_search) body += "<th>search</th>";
    if (const std::string budget = BudgetSentence(doc); !budget.empty())
      body = "<p class=\"budget\">" + EscapeHtml(budget) + "</p>\n" + body;
    body += "</tr></thead><tbody>\n";
    for (const auto& k : keys) {
      const json& e = (*q)[k];
      const auto lo = Lo(e), hi = Hi(e);
      const std::string side = e.is_object() ? FindString(e, "rigorous_side").value_or("") : "";
      std::string certified = "—";
      bool ok = false;
      if ((side == "upper" || side == "hi") && hi && std::isfinite(*hi)) {
        certified = HtmlSymbol(k) + " ≤ " + NumberHtml(*hi, Rounding::kUp);
        ok = true;
      } else if ((side == "lower" || side == "lo") && lo && std::isfinite(*lo)) {
        certified = HtmlSymbol(k) + " ≥ " + NumberHtml(*lo, Rounding::kDown);
        ok = true;
      } else if ((side == "both" || side == "enclosure") && lo && hi && std::isfinite(*lo) && std::isfinite(*hi)) {
        certified = HtmlSymbol(k) + " ∈ " + EscapeHtml(FormatEnclosure(lo, hi));
        ok = true;
      }
      if (e.is_object() && e.contains("ok") && e["ok"].is_boolean() && !e["ok"].get<bool>()) ok = false;
      if (!ok) certified = "<span class=\"bad-text\">not certified</span>";
      std::string enclosure = EscapeHtml(EnclosureText(&e));
      if (lo || hi) {
        enclosure = "<span class=\"num\" title=\"[" + EscapeHtml(lo ? FormatLossless(*lo) : "?") + ", " +
                    EscapeHtml(hi ? FormatLossless(*hi) : "?") + "]\">" + enclosure + "</span>";
      }
      const json* witness = e.is_object() && e.contains("witness") ? &e["witness"] : nullptr;
      body += std::string("<tr") + (ok ? "" : " class=\"bad-row\"") + "><td class=\"formula\">" +
              HtmlSymbol(k) + "</td><td>" + EscapeHtml(QuantityDefinition(k)) + "</td><td>" +
              enclosure + "</td><td>" + certified + "</td><td>" +
              (side.empty() ? "—" : EscapeHtml(side)) + "</td><td>" +
              (witness && !witness->is_null() ? EscapeHtml(FormatScalar(*witness)) : std::string("—")) + "</td>";
      if (any_search) {
        std::string search;
        if (e.is_object()) {
          if (const json* boxes = Find(e, "boxes")) search += EscapeHtml(FormatScalar(*boxes)) + " boxes";
          if (auto sec = FindNumber(e, "seconds")) search += (search.empty() ? "" : ", ") + EscapeHtml(FormatApprox(*sec, 3)) + " s";
          if (auto stop = FindString(e, "stop"); stop && !stop->empty()) search += (search.empty() ? "" : ", ") + EscapeHtml(*stop);
          if (auto by = FindString(e, "stopped_by"); by && !by->empty())
            search += (search.empty() ? "" : ", ") + std::string("stopped by ") + EscapeHtml(*by);
          if (auto note = FindString(e, "note"); note && !note->empty()) search += "<div class=\"note\">" + EscapeHtml(*note) + "</div>";
        }
        body += "<td>" + (search.empty() ? std::string("—") : search) + "</td>";
      }
      body += "</tr>\n";
    }
    body += "</tbody></table>\n";
  }
  if (have_p) {
    body += "<h3>Problems found</h3>\n<ul class=\"problems\">";
    for (const json& p : *problems) body += "<li>" + EscapeHtml(FormatScalar(p)) + "</li>";
    body += "</ul>\n";
  }
  if (have_f) {
    body += "<h3>Findings</h3>\n<p>Each required inequality, checked with interval arithmetic; the "
            "margin encloses bound minus quantity (CERTIFIED needs a non-negative lower end).</p>\n" +
            TableOfObjects(*findings, {"check", "verdict", "margin", "reason", "detail", "witness"}, "data findings");
  }
  return Section("quantities", "Certified quantities", body);
}

std::string HtmlTable1Section(const json& doc) {
  const json* bounds = Find(doc, "bounds");
  const json* errata = Find(doc, "errata");
  const bool have_bounds = bounds && bounds->is_object() && !bounds->empty();
  const bool have_errata = errata && !errata->is_null() && !errata->empty();
  if (!have_bounds && !have_errata) return "";
  std::string body;
  std::set<std::string> refs;
  if (have_bounds) {
    body += "<p>Admissible bounds for the measurement error ē, the system disturbance q̄ and the "
            "other parameters. The <i>as printed</i> column evaluates the seed paper's formulas "
            "(Table 1) and is <b>not certified</b>; the <i>provable</i> column is the corrected "
            "statement (docs/theory.md section 3.5), computed from the rigorous ends of the quantities. "
            "Upper limits are printed rounded down and lower limits rounded up, so every printed "
            "limit is itself admissible.</p>\n";
    std::vector<std::string> methods;
    for (bounds::Method m : {bounds::Method::kDia, bounds::Method::kObc, bounds::Method::kInfc}) {
      if (bounds->contains(bounds::ToString(m))) methods.push_back(bounds::ToString(m));
    }
    for (auto it = bounds->begin(); it != bounds->end(); ++it) {
      if (std::find(methods.begin(), methods.end(), it.key()) == methods.end()) methods.push_back(it.key());
    }
    body += "<table class=\"data table1\"><thead><tr><th>method</th><th>bound</th>"
            "<th>as printed (seed, not certified)</th><th>provable</th><th>errata</th></tr></thead><tbody>\n";
    for (const auto& m : methods) {
      const json& entry = (*bounds)[m];
      if (!entry.is_object()) {
        body += "<tr><td><b>" + EscapeHtml(m) + "</b></td><td colspan=\"4\">" + HtmlJsonValue(entry, 1) + "</td></tr>\n";
        continue;
      }
      const json* paper = FirstOf(entry, {"paper", "seed", "printed"});
      const json* provable = FirstOf(entry, {"provable", "corrected"});
      const json* rows_json = Find(entry, "rows");
      // Rows: the document's own list when present (with labels, kinds and errata), else the
      // union of the keys of the two columns.
      struct Row {
        std::string key;
        const json* row;
      };
      std::vector<Row> rows;
      std::set<std::string> seen;
      if (rows_json && rows_json->is_array()) {
        for (const json& r : *rows_json) {
          if (auto k = r.is_object() ? FindString(r, "key") : std::nullopt; k && seen.insert(*k).second) rows.push_back({*k, &r});
        }
      }
      for (const json* side : {paper, provable}) {
        if (!side || !side->is_object()) continue;
        for (const char* k : {"ebar", "qbar", "delta"}) {
          if (side->contains(k) && seen.insert(k).second) rows.push_back({k, nullptr});
        }
        for (auto it = side->begin(); it != side->end(); ++it) {
          if (seen.insert(it.key()).second) rows.push_back({it.key(), nullptr});
        }
      }
      std::string extra;
      if (auto status = FindString(entry, "status"); status && !status->empty()) {
        extra += "<div class=\"bad-text\">" + EscapeHtml(*status) + "</div>";
      }
      if (auto beta = FindNumber(entry, "beta")) extra += "<div class=\"note\">β = " + EscapeHtml(FormatLossless(*beta)) + "</div>";
      if (rows.empty()) {
        body += "<tr><td><b>" + EscapeHtml(m) + "</b>" + extra + "</td><td colspan=\"4\">" + HtmlJsonValue(entry, 1) + "</td></tr>\n";
        continue;
      }
      bool first = true;
      for (const auto& [k, row] : rows) {
        auto cell = [&](const json* side, const char* row_key) -> const json* {
          if (row && row->contains(row_key)) return &(*row)[row_key];
          return side && side->is_object() && side->contains(k) ? &(*side)[k] : nullptr;
        };
        const json* p = cell(paper, "paper");
        const json* v = cell(provable, "provable");
        const std::string kind = BoundKind(k, v ? v : p, row);
        body += "<tr>";
        if (first) {
          body += "<td rowspan=\"" + std::to_string(rows.size()) + "\"><b>" + EscapeHtml(m) + "</b>" + extra + "</td>";
          first = false;
        }
        std::string label = EscapeHtml(k);
        if (row) {
          if (auto l = FindString(*row, "label"); l && !l->empty()) label += "<div class=\"formula\">" + EscapeHtml(*l) + "</div>";
          if (auto n = FindString(*row, "note"); n && !n->empty()) label += "<div class=\"note\">" + EscapeHtml(*n) + "</div>";
        }
        const std::string links = row && row->contains("errata") ? ErrataLinks((*row)["errata"], &refs) : "";
        body += "<td>" + label + "</td><td class=\"paper\">" + BoundCell(k, p, kind, &refs) +
                "</td><td class=\"provable\">" + BoundCell(k, v, kind, &refs) + "</td><td>" +
                (links.empty() ? "—" : links) + "</td></tr>\n";
      }
    }
    body += "</tbody></table>\n";
  }
  if (const json* certified = Find(doc, "certified"); certified && certified->is_object() && !certified->empty()) {
    body += "<h3>Parameters of this certificate</h3>\n<p>The certificate holds at these values "
            "(exact doubles):</p>\n<table class=\"kv certified\">\n";
    for (auto it = certified->begin(); it != certified->end(); ++it) {
      body += "<tr><th class=\"formula\">" + HtmlSymbol(it.key()) + "</th><td>" +
              HtmlJsonValue(it.value(), 1) + "</td></tr>\n";
    }
    body += "</table>\n";
  }
  if (have_errata) {
    json rows = json::array();
    if (errata->is_array()) {
      for (const json& e : *errata) rows.push_back(e.is_object() ? e : json{{"id", e}});
    } else if (errata->is_object()) {
      for (auto it = errata->begin(); it != errata->end(); ++it) {
        json row = it.value().is_object() ? it.value() : json{{"issue", it.value()}};
        if (!row.contains("id")) row["id"] = it.key();
        rows.push_back(row);
      }
    }
    // Errata that change a printed number first; the rest of the list folded away.
    json changing = json::array(), others = json::array();
    for (const json& r : rows) {
      const std::string id = r.contains("id") ? FormatScalar(r["id"]) : "";
      const bool affects = r.contains("affects") && r["affects"].is_array() && !r["affects"].empty();
      (refs.count(id) || affects || !r.contains("affects") ? changing : others).push_back(r);
    }
    const std::vector<std::string> preferred = {"id", "location", "where", "issue", "summary",
                                                "corrected", "correction", "effect", "affects"};
    auto table = [&](const json& list) {
      const auto cols = Columns(list, preferred);
      std::string t = "<table class=\"data errata\"><thead><tr>";
      for (const auto& c : cols) t += "<th>" + EscapeHtml(c) + "</th>";
      t += "</tr></thead><tbody>\n";
      for (const json& r : list) {
        const std::string id = r.contains("id") ? FormatScalar(r["id"]) : "";
        t += "<tr id=\"erratum-" + EscapeHtml(id) + "\"" + (refs.count(id) ? " class=\"referenced\"" : "") + ">";
        for (const auto& c : cols) t += "<td>" + (r.contains(c) ? CellHtml(r[c]) : std::string("—")) + "</td>";
        t += "</tr>\n";
      }
      return t + "</tbody></table>\n";
    };
    if (!changing.empty()) body += "<h3>Errata that change these bounds</h3>\n" + table(changing);
    if (!others.empty()) {
      body += "<details><summary>Other errata of the seed (" + std::to_string(others.size()) +
              ")</summary>\n" + table(others) + "</details>\n";
    }
  }
  return Section("table1", "Table 1: admissible disturbance bounds, as printed and as provable", body);
}

std::string HtmlRadiiSection(const json& doc) {
  RadiiSpec spec;
  spec.id = "radii-svg";
  spec.title = "Radii of the certificate";
  // A radius: an enclosure from "quantities", else a number from "constants" (verify) or "parameters".
  auto lookup = [&](const std::string& key) -> const json* {
    for (const std::string prefix : {"quantities.", "constants.", "parameters.", "problem."}) {
      const json* v = Find(doc, prefix + key);
      if (v && (AsNumber(*v) || Lo(*v) || Hi(*v))) return v;
    }
    return nullptr;
  };
  auto text = [](const json& v) { return AsNumber(v) ? FormatLossless(*AsNumber(v)) : EnclosureText(&v); };
  struct Spec {
    const char* key;
    const char* color;
    bool dashed;
  };
  for (const Spec& r : {Spec{"S", "#1f77b4", false}, Spec{"Sstar", "#d62728", false}, Spec{"Rc", "#7f7f7f", true},
                        Spec{"s", "#2ca02c", false}, Spec{"shat", "#17becf", true}, Spec{"sstar", "#9467bd", false}}) {
    const json* v = lookup(r.key);
    if (!v) continue;
    if (auto rep = Representative(*v)) spec.radii.push_back({TextSymbol(r.key), *rep, text(*v), r.color, r.dashed});
  }
  if (spec.radii.size() < 2) return "";
  const json* sstar = lookup("sstar");
  const json* outer_q = lookup("Rc") ? lookup("Rc") : lookup("Sstar");
  const auto inner = sstar ? Representative(*sstar) : std::nullopt;
  const auto outer = outer_q ? Representative(*outer_q) : std::nullopt;
  if (inner && outer) {
    spec.annulus = std::make_pair(*inner / 2, *outer);
    spec.annulus_label = std::string("decay annulus s*/2 ≤ ‖x‖ ≤ ") + (lookup("Rc") ? "R_c" : "S*");
  }
  std::string body = RenderSvgRadii(spec);
  body += "<p class=\"caption\">Trajectories start in B(S), stay in B(S*) (plus the inter-sample "
          "excursion) and end in B(s); the constants hold on B(R_c), the decay rate w̄ is taken over "
          "the shaded annulus, and below s* the sampled states need not decrease L.</p>\n";
  return Section("radii", "Radii", body);
}

std::string HtmlDecaySection(const json& doc) {
  const json* samples = Find(doc, "decay_samples");
  const json* cex = Find(doc, "counterexample");
  const auto wbar_lo = FirstNumber(doc, {"quantities.wbar"}, "lo");
  const bool have_samples = samples && samples->is_array() && !samples->empty();
  if (!have_samples && !cex) return "";
  PlotSpec plot;
  plot.id = "decay-svg";
  plot.title = "Decay rate w(x) on the annulus";
  plot.x.label = "‖x‖";
  plot.y.label = "w(x)";
  PlotSeries pts;
  pts.kind = SeriesKind::kScatter;
  pts.label = "sampled w(x)";
  pts.color = "#1f77b4";
  pts.marker_radius = 2.0;
  pts.opacity = 0.7;
  std::optional<double> min_w;
  if (have_samples) {
    for (const json& p : *samples) {
      const json* norm = FirstOf(p, {"norm", "r", "abs_x"});
      const json* w = FirstOf(p, {"w", "decay"});
      const auto n = norm ? AsNumber(*norm) : std::nullopt;
      const auto v = w ? AsNumber(*w) : std::nullopt;
      if (!n || !v) continue;
      pts.x.push_back(*n);
      pts.y.push_back(*v);
      if (std::isfinite(*v)) min_w = min_w ? std::min(*min_w, *v) : *v;
    }
  }
  std::vector<double> ys = pts.y;
  if (wbar_lo) ys.push_back(*wbar_lo);
  plot.y.log = WantsLogAxis(ys);
  plot.series.push_back(pts);
  if (wbar_lo) plot.rules.push_back({false, *wbar_lo, "certified w̄ ≥ " + FormatRounded(*wbar_lo, Rounding::kDown), "#d62728", false});
  const auto sstar = FirstNumber(doc, {"quantities.sstar", "constants.sstar"}, "lo");
  if (sstar) plot.rules.push_back({true, *sstar / 2, "s*/2", "#9467bd", true});
  const auto Rc = FirstNumber(doc, {"quantities.Rc", "parameters.Rc", "constants.Rc"});
  const auto Sstar = FirstNumber(doc, {"quantities.Sstar", "constants.Sstar"});
  if (Rc) {
    plot.rules.push_back({true, *Rc, "R_c", "#7f7f7f", true});
  } else if (Sstar) {
    plot.rules.push_back({true, *Sstar, "S*", "#7f7f7f", true});
  }
  const auto outer = Rc ? Rc : Sstar;
  if (sstar && outer && *sstar / 2 < *outer) {
    plot.spans.push_back({*sstar / 2, *outer, std::string("annulus s*/2 ≤ ‖x‖ ≤ ") + (Rc ? "R_c" : "S*"), "#e3eef9"});
  }
  std::string cex_text;
  if (cex && cex->is_object()) {
    const json* x = FirstOf(*cex, {"x", "point"});
    std::optional<double> n = cex->contains("norm") ? AsNumber((*cex)["norm"]) : std::nullopt;
    if (!n && x) n = VectorNorm(*x);
    const json* w = FirstOf(*cex, {"w", "decay"});
    auto wv = w ? AsNumber(*w) : std::nullopt;
    if (!wv && cex->contains("min_dini")) {
      // w(x) = -min_u D_{f(x,u)} L(x); the enclosure's midpoint places the marker.
      const auto [lo, hi] = EnclosureEnds((*cex)["min_dini"]);
      if (lo && hi) wv = -0.5 * (*lo + *hi);
    }
    if (n) plot.rules.push_back({true, *n, "counterexample ‖x‖", "#d62728", false});
    if (n && wv && (!plot.y.log || *wv > 0)) {
      PlotSeries c;
      c.kind = SeriesKind::kScatter;
      c.marker = Marker::kCross;
      c.marker_radius = 6;
      c.color = "#d62728";
      c.label = "counterexample";
      c.x = {*n};
      c.y = {*wv};
      plot.series.push_back(c);
    }
    cex_text = "<h3>Counterexample</h3>\n" + KeyValueTable(*cex, {"x", "norm", "min_dini", "L", "check", "margin", "meaning"}, 1);
  } else if (cex && !cex->is_null()) {
    cex_text = "<h3>Counterexample</h3>\n<p>" + HtmlJsonValue(*cex, 1) + "</p>\n";
  }
  std::string body;
  if (have_samples || (cex && cex->is_object())) body += RenderSvgPlot(plot);
  if (have_samples) {
    body += "<p class=\"caption\">" + std::to_string(pts.x.size()) +
            " sampled states (double arithmetic, illustration only";
    if (auto note = FindString(doc, "decay_samples_note")) body += "; " + EscapeHtml(*note);
    body += ")";
    if (min_w) body += "; smallest sampled w = " + EscapeHtml(FormatApprox(*min_w));
    if (wbar_lo) body += "; certified lower bound w̄ ≥ " + EscapeHtml(FormatRounded(*wbar_lo, Rounding::kDown));
    body += ".</p>\n";
  }
  body += cex_text;
  return Section("decay", "Decay margin over the annulus", body);
}

std::string HtmlChecksSection(const json& doc) {
  const json* checks = Find(doc, "checks");
  if (!checks || !checks->is_array() || checks->empty()) return "";
  auto cols = Columns(*checks, {"name", "version", "samples", "violations", "skipped", "min_slack",
                                "witness", "hypotheses_met"});
  // The long texts go inside the name and status cells, so the table fits the page.
  cols.erase(std::remove_if(cols.begin(), cols.end(),
                            [](const std::string& c) { return c == "inequality" || c == "hypotheses"; }),
             cols.end());
  std::string body =
      "<p>Decay inequalities of docs/theory.md section 4 evaluated on sampled states. A sampled check "
      "is evidence, not a proof: \"0 violations\" means none was found among the samples. "
      "<i>paper</i> (seed) rows test the paper's claims, <i>provable</i> rows the corrected "
      "statements; a provable violation with its hypotheses met indicates a bug. A row whose "
      "hypotheses fail, or where no state was evaluated, is <i>not checked</i>: it shows nothing, "
      "whatever its counts.</p>\n"
      "<table class=\"data checks\"><thead><tr>";
  for (const auto& c : cols) body += "<th>" + EscapeHtml(c) + "</th>";
  body += "<th>status</th></tr></thead><tbody>\n";
  for (const json& r : *checks) {
    const auto violations = r.is_object() && r.contains("violations") ? AsNumber(r["violations"]) : std::nullopt;
    const std::string version = r.is_object() ? FindString(r, "version").value_or("") : "";
    std::string status = "—", cls;
    const auto row_status = r.is_object() ? FindString(r, "status") : std::nullopt;
    const auto samples = r.is_object() && r.contains("samples") ? AsNumber(r["samples"]) : std::nullopt;
    const bool unmet = r.is_object() && r.contains("hypotheses_met") && r["hypotheses_met"] == false;
    if ((row_status && *row_status == "not-checked") || (!row_status && (unmet || (samples && *samples == 0)))) {
      // Never shown as holding: its hypotheses failed or no state was evaluated.
      status = "NOT CHECKED";
      if (auto why = FindString(r, "status_reason"); why && !why->empty()) status += ": " + EscapeHtml(*why);
      else if (unmet) status += " (hypotheses not met)";
      else status += " (no state evaluated)";
      if (violations && *violations > 0) status += " (" + EscapeHtml(FormatApprox(*violations)) + " violations, not evidence)";
      cls = "warn-row";
    } else if (violations) {
      if (*violations == 0) {
        status = "no violation found";
        cls = "ok-row";
      } else if (version == "seed" || version == "paper") {
        status = "paper claim violated";
        cls = "warn-row";
      } else if (r.contains("hypotheses_met") && r["hypotheses_met"] == false) {
        status = "violated (hypotheses not met)";
        cls = "warn-row";
      } else {
        status = "VIOLATED";
        cls = "bad-row";
      }
    }
    body += "<tr" + (cls.empty() ? std::string() : " class=\"" + cls + "\"") + ">";
    for (const auto& c : cols) {
      std::string cell = r.is_object() && r.contains(c) ? CellHtml(r[c]) : std::string("—");
      if (c == "name" && r.is_object()) {
        if (auto q = FindString(r, "inequality"); q && !q->empty()) cell += "<div class=\"formula note\">" + EscapeHtml(*q) + "</div>";
      }
      body += "<td>" + cell + "</td>";
    }
    if (auto h = r.is_object() ? FindString(r, "hypotheses") : std::nullopt; h && !h->empty()) {
      status += "<details><summary>hypotheses</summary><div class=\"note\">" + EscapeHtml(*h) + "</div></details>";
    }
    body += "<td>" + status + "</td></tr>\n";
  }
  body += "</tbody></table>\n";
  if (const json* summary = Find(doc, "summary"); summary && summary->is_object()) {
    body += "<h3>Summary</h3>\n" + KeyValueTable(*summary, {}, 1);
  }
  if (const json* constants = Find(doc, "constants"); constants && constants->is_object()) {
    body += "<h3>Constants used</h3>\n" + KeyValueTable(*constants, {"source", "certified"}, 1);
  }
  return Section("checks", "Lemma checks", body);
}

namespace {

struct Curve {
  std::string label;
  std::vector<double> t, mean, std;
};

std::optional<Curve> ParseCurve(const json& c, const std::string& label) {
  Curve cv{label, Numbers(FirstOf(c, {"t", "time"})), Numbers(FirstOf(c, {"mean_norm", "mean", "abs_mean"})),
           Numbers(FirstOf(c, {"std_norm", "std", "stddev"}))};
  if (cv.t.empty() || cv.mean.empty()) return std::nullopt;
  return cv;
}

/// One plot: a line per curve, each with its ± std band.
std::string CurvePlot(const std::vector<Curve>& curves, const std::string& id, const std::string& title,
                      int width, int height, double band_opacity) {
  std::vector<double> all;
  for (const auto& c : curves) all.insert(all.end(), c.mean.begin(), c.mean.end());
  PlotSpec p;
  p.id = id;
  p.title = title;
  p.x.label = "t";
  p.y.label = "‖x‖";
  p.y.log = WantsLogAxis(all);
  p.width = width;
  p.height = height;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    const std::string color = PlotPalette()[i % PlotPalette().size()];
    if (c.std.size() == c.mean.size()) {
      PlotSeries band;
      band.kind = SeriesKind::kBand;
      band.color = color;
      band.opacity = band_opacity;
      band.x = c.t;
      for (std::size_t k = 0; k < c.mean.size(); ++k) {
        band.y.push_back(std::max(0.0, c.mean[k] - c.std[k]));
        band.y_upper.push_back(c.mean[k] + c.std[k]);
      }
      if (curves.size() == 1) band.label = "± ‖std‖";
      p.series.push_back(std::move(band));
    }
    PlotSeries mean;
    mean.label = curves.size() == 1 ? "‖mean‖" : c.label;
    mean.color = color;
    mean.x = c.t;
    mean.y = c.mean;
    p.series.push_back(std::move(mean));
  }
  return RenderSvgPlot(p);
}

constexpr const char* kCurveCaption =
    "As in the seed's Figures 4 and 5: the norm of the mean of the trajectories x<sup>i</sup>(t) "
    "(lines) and a band of ± the norm of their component-wise standard deviation (shaded, clipped "
    "at 0). Simulation in double arithmetic: evidence, not a certificate.";

}  // namespace

std::string HtmlSimulationSection(const json& doc) {
  const json* curves = Find(doc, "curves");
  std::string body;
  json stats = json::object();
  for (const char* k : {"M", "D", "seconds_per_run", "runs", "integrator"}) {
    if (const json* v = Find(doc, k); v && !(v->is_array() && std::string(k) == "runs")) stats[k] = *v;
  }
  if (const json* runs = Find(doc, "runs"); runs && runs->is_array()) stats["runs"] = runs->size();
  if (!stats.empty()) {
    body += "<table class=\"kv sim-stats\">\n";
    static const std::map<std::string, std::string> names = {
        {"M", "M = ‖mean over the runs of x(t_f)‖"}, {"D", "D = ‖component-wise std of x(t_f)‖"},
        {"seconds_per_run", "seconds per run"}, {"runs", "runs"}, {"integrator", "integrator"}};
    for (auto it = stats.begin(); it != stats.end(); ++it) {
      body += "<tr><th>" + EscapeHtml(names.at(it.key())) + "</th><td>" + CellHtml(it.value()) + "</td></tr>\n";
    }
    body += "</table>\n";
  }
  std::vector<Curve> parsed;
  if (curves && curves->is_array()) {
    for (std::size_t i = 0; i < curves->size(); ++i) {
      if (auto c = ParseCurve((*curves)[i], CurveLabel((*curves)[i], "curve " + std::to_string(i + 1)))) parsed.push_back(*c);
    }
  } else if (curves && curves->is_object()) {
    if (auto c = ParseCurve(*curves, CurveLabel(doc.value("parameters", json::object()), "simulation"))) {
      parsed.push_back(*c);
    } else {
      for (auto it = curves->begin(); it != curves->end(); ++it) {
        if (auto c = ParseCurve(it.value(), CurveLabel(it.value(), it.key()))) parsed.push_back(*c);
      }
    }
  }
  if (parsed.size() == 1) {
    body += CurvePlot(parsed, "sim-1-svg", parsed[0].label, 820, 380, 1.0);
    body += std::string("<p class=\"caption\">") + kCurveCaption + "</p>\n";
  } else if (!parsed.empty()) {
    body += CurvePlot(parsed, "sim-overview-svg", "‖mean of x(t)‖ over the runs", 820, 380, 0.0);
    body += "<div class=\"small-multiples\">\n";
    for (std::size_t i = 0; i < parsed.size(); ++i) {
      body += CurvePlot({parsed[i]}, "sim-" + std::to_string(i + 1) + "-svg", parsed[i].label, 400, 250, 1.0);
    }
    body += std::string("</div>\n<p class=\"caption\">") + kCurveCaption + "</p>\n";
  }
  if (const json* runs = Find(doc, "runs"); runs && runs->is_array() && !runs->empty()) {
    body += "<details><summary>Runs (" + std::to_string(runs->size()) + ")</summary>\n" +
            TableOfObjects(*runs, {"final_norm", "max_norm", "seconds", "diverged", "x0", "x_final"}) +
            "</details>\n";
  }
  if (body.empty()) return "";
  return Section("simulation", "Simulation", body);
}

/// The seed's Tables 3/4 layout for `cells`: per (method, delta) a grid ē (rows, descending) × q̄
/// (columns, descending) of ours / paper; `groups` and `order` receive the grouping.
std::string ReproductionGridTables(
    const json& cells, std::map<std::pair<std::string, std::string>, std::vector<const json*>>& groups,
    std::vector<std::pair<std::string, std::string>>& order) {
  std::string body;
  {
    for (const json& c : cells) {
      if (!c.is_object()) continue;
      const std::string m = c.contains("method") ? FormatScalar(c["method"]) : "";
      const std::string d = c.contains("delta") ? FormatScalar(c["delta"]) : "";
      auto key = std::make_pair(m, d);
      if (!groups.count(key)) order.push_back(key);
      groups[key].push_back(&c);
    }
    for (const auto& key : order) {
      const auto& rows = groups[key];
      std::vector<double> es, qs;
      for (const json* c : rows) {
        if (auto e = FindNumber(*c, "ebar")) es.push_back(*e);
        if (auto q = FindNumber(*c, "qbar")) qs.push_back(*q);
      }
      auto uniq_desc = [](std::vector<double>& v) {
        std::sort(v.begin(), v.end(), std::greater<>());
        v.erase(std::unique(v.begin(), v.end()), v.end());
      };
      uniq_desc(es);
      uniq_desc(qs);
      for (const char* metric : {"M", "D"}) {
        const std::string paper_key = std::string("paper_") + metric;
        body += "<table class=\"data repro\"><caption>" + EscapeHtml(key.first) + ", " + metric +
                ", δ = " + EscapeHtml(key.second) + "</caption><thead><tr><th></th>";
        for (double q : qs) body += "<th>q̄ = " + EscapeHtml(FormatApprox(q)) + "</th>";
        body += "</tr></thead><tbody>\n";
        for (double e : es) {
          body += "<tr><th>ē = " + EscapeHtml(FormatApprox(e)) + "</th>";
          for (double q : qs) {
            const json* cell = nullptr;
            for (const json* c : rows) {
              if (FindNumber(*c, "ebar") == e && FindNumber(*c, "qbar") == q) cell = c;
            }
            std::string text = "—";
            if (cell) {
              const json* ours = Find(*cell, metric);
              const json* paper = Find(*cell, paper_key);
              text = (ours ? CellHtml(*ours) : std::string("—")) + " / <span class=\"paper\">" +
                     (paper ? CellHtml(*paper) : std::string("—")) + "</span>";
            }
            body += "<td>" + text + "</td>";
          }
          body += "</tr>\n";
        }
        body += "</tbody></table>\n";
      }
    }
  }
  return body;
}

/// One line naming the setup that produced a table (docs/reproduction.md).
std::string SetupLine(const json* setup) {
  if (!setup || !setup->is_object()) return "";
  std::string text = "<p class=\"setup\">Setup <b>" +
                     EscapeHtml(setup->contains("name") ? FormatScalar((*setup)["name"]) : "?") + "</b>";
  if (setup->contains("canonical")) text += " (<code>" + EscapeHtml(FormatScalar((*setup)["canonical"])) + "</code>)";
  if (setup->contains("description")) text += ": " + EscapeHtml(FormatScalar((*setup)["description"]));
  return text + ".</p>\n";
}

std::string HtmlReproductionSection(const json& doc) {
  const json* cells = Find(doc, "cells");
  const json* table2 = Find(doc, "table2");
  const json* claims = Find(doc, "claims");
  std::string body;
  std::map<std::pair<std::string, std::string>, std::vector<const json*>> groups;
  std::vector<std::pair<std::string, std::string>> order;
  if (cells && cells->is_array() && !cells->empty()) {
    body += SetupLine(Find(doc, "setup"));
    body += "<p>Statistics over the runs, ours beside the paper's (Tables 3 and 4), with M and D as "
            "the setup defines them (default: M = ‖mean of x<sup>i</sup>(t<sub>f</sub>)‖, "
            "D = ‖std of x<sup>i</sup>(t<sub>f</sub>)‖); cells read <i>ours</i> / "
            "<span class=\"paper\">paper</span>.</p>\n";
    body += ReproductionGridTables(*cells, groups, order);
    // Figures 4 and 5: per (method, delta), the curves of every (ebar, qbar) cell.
    int figure = 0;
    for (const auto& key : order) {
      std::vector<Curve> curves;
      for (const json* c : groups[key]) {
        if (const json* cv = Find(*c, "curves")) {
          const std::string label = "ē = " + (c->contains("ebar") ? FormatScalar((*c)["ebar"]) : "?") +
                                    ", q̄ = " + (c->contains("qbar") ? FormatScalar((*c)["qbar"]) : "?");
          if (auto parsed = ParseCurve(*cv, label)) curves.push_back(*parsed);
        }
      }
      if (curves.empty()) continue;
      body += CurvePlot(curves, "repro-" + std::to_string(++figure) + "-svg",
                        key.first + ", δ = " + key.second + ": ‖mean x(t)‖ ± ‖std‖", 820, 400, 0.35);
    }
    if (figure > 0) body += std::string("<p class=\"caption\">") + kCurveCaption + "</p>\n";
  }
  if (table2 && !table2->is_null()) {
    body += "<h3>Table 2: computation time per initial value</h3>\n";
    body += table2->is_array() ? TableOfObjects(*table2, {"method", "delta", "seconds_per_initial_value", "paper_seconds_per_initial_value", "speedup", "seconds", "paper_seconds"})
                               : HtmlJsonValue(*table2, 1);
  }
  if (claims && claims->is_array() && !claims->empty()) {
    body += "<h3>Claims of the paper</h3>\n" +
            TableOfObjects(*claims, {"id", "statement", "claim", "cells", "ours_holds_in", "paper_holds_in", "ours_holds", "paper_holds", "holds", "evidence"});
  } else if (claims && !claims->is_null()) {
    body += "<h3>Claims of the paper</h3>\n" + HtmlJsonValue(*claims, 1);
  }
  if (const json* fit = Find(doc, "fit"); fit && fit->is_object()) {
    body += "<h3>Fit of the candidate setups to the paper's Tables 3/4</h3>\n";
    if (const json* note = Find(*fit, "note")) body += "<p>" + EscapeHtml(FormatScalar(*note)) + ".</p>\n";
    if (const json* candidates = Find(*fit, "candidates"); candidates && candidates->is_array()) {
      json top = json::array();
      for (std::size_t i = 0; i < candidates->size() && i < 16; ++i) top.push_back((*candidates)[i]);
      body += TableOfObjects(top, {"setup", "median_rel_error_M", "median_rel_error_D", "score",
                                   "claims_holding", "claims_agreeing", "claims", "cells"});
      if (candidates->size() > 16)
        body += "<p>" + std::to_string(candidates->size() - 16) + " more candidates in the JSON.</p>\n";
    }
    if (const json* best = Find(*fit, "best_cells"); best && best->is_array() && !best->empty()) {
      body += "<h3>Tables 3/4 under the best-fitting setup</h3>\n" + SetupLine(Find(*fit, "best_setup"));
      std::map<std::pair<std::string, std::string>, std::vector<const json*>> best_groups;
      std::vector<std::pair<std::string, std::string>> best_order;
      body += ReproductionGridTables(*best, best_groups, best_order);
    }
  }
  if (body.empty()) return "";
  return Section("reproduction", "Reproduction of the case study", body);
}

std::string HtmlProvenanceSection(const json& doc) {
  const json* p = Find(doc, "provenance");
  std::string body;
  json head = json::object();
  if (const json* c = Find(doc, "command")) head["command"] = *c;
  if (const json* v = Find(doc, "schema_version")) head["schema_version"] = *v;
  for (const char* k : {"wall_seconds", "threads", "integrator"}) {
    if (const json* v = Find(doc, k)) head[k] = *v;
  }
  if (!head.empty()) body += KeyValueTable(head, {"command", "schema_version"}, 0);
  if (p && p->is_object()) {
    body += KeyValueTable(*p, {"tool_version", "version", "git_commit", "command_line", "seed",
                               "seeds", "tolerances", "budgets", "machine", "phases",
                               "wall_seconds"}, 0);
  } else if (p) {
    body += HtmlJsonValue(*p, 0);
  }
  if (!p) body += "<p class=\"note\">The document carries no provenance section.</p>\n";
  return Section("provenance", "Provenance", body);
}

std::string HtmlOtherSection(const json& doc) {
  if (!doc.is_object()) return "";
  json rest = json::object();
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (!RenderedTopLevelKeys().count(it.key())) rest[it.key()] = it.value();
  }
  if (rest.empty()) return "";
  return Section("other", "Other data in the result", KeyValueTable(rest, {}, 0));
}

}  // namespace fbv::reports

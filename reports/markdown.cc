// RenderMarkdown (reports/report.h): the summary written beside the HTML report.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "reports/html_format.h"
#include "reports/html_sections.h"
#include "reports/report.h"

namespace fbv::reports {

using nlohmann::json;

namespace {

std::string Md(const std::string& text) { return EscapeMarkdown(text); }

std::string MdScalar(const json& v) {
  if (v.is_number_float() && IsNoLimit(v.get<double>())) return kNoLimit;
  if (v.is_number_float()) return Md(FormatLossless(v.get<double>()));
  if (IsEnclosure(v)) return Md(FormatScalar(v));
  if (v.is_primitive() || v.is_array()) return Md(FormatScalar(v));
  return "`" + v.dump() + "`";
}

/// An input of the run (S, s, the parameters) as the user typed it: the tight enclosure of a
/// decimal as that decimal (FormatTyped), everything else as MdScalar.
std::string MdInput(const json& v) {
  if (IsEnclosure(v)) {
    const auto [lo, hi] = EnclosureEnds(v);
    if (lo && hi) return Md(FormatTyped(*lo, *hi));
  }
  return MdScalar(v);
}

std::string Row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const auto& c : cells) out += " " + (c.empty() ? std::string("—") : c) + " |";
  return out + "\n";
}

std::string Header(const std::vector<std::string>& cells) {
  std::string out = Row(cells) + "|";
  for (std::size_t i = 0; i < cells.size(); ++i) out += "---|";
  return out + "\n";
}

/// "key: value" lines of a nested object, keys joined with dots.
void Flatten(const json& v, const std::string& prefix, std::vector<std::string>& lines) {
  if (v.is_object() && !v.empty() && !IsEnclosure(v)) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      Flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), lines);
    }
    return;
  }
  if (v.is_array() && !v.empty() && std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_object(); })) {
    for (std::size_t i = 0; i < v.size(); ++i) Flatten(v[i], prefix + "[" + std::to_string(i) + "]", lines);
    return;
  }
  lines.push_back("- " + Md(prefix) + ": " + MdScalar(v));
}

std::optional<double> Num(const json& obj, const char* key) {
  return obj.is_object() && obj.contains(key) ? AsNumber(obj[key]) : std::nullopt;
}

std::string MdBound(const std::string& key, const json* entry, std::string kind) {
  if (entry == nullptr) return "";
  if (entry->is_null()) return "not defined";
  std::optional<double> value = AsNumber(*entry);
  std::string formula;
  if (entry->is_object()) {
    for (const char* k : {"value", "bound"}) {
      if (!value) value = Num(*entry, k);
    }
    if (auto side = FindString(*entry, "side")) kind = *side == "lower" ? "lower-limit" : "upper-limit";
    if (auto k = FindString(*entry, "kind")) kind = *k;
    formula = FindString(*entry, "formula").value_or("");
  } else if (!value) {
    return Md(FormatScalar(*entry));
  }
  if (kind.empty()) kind = key.size() > 4 && key.compare(key.size() - 4, 4, "_min") == 0 ? "lower-limit" : "upper-limit";
  const bool upper_limit = kind != "lower-limit" && kind != "value";
  if (!value && entry->is_object()) {
    const auto [lo, hi] = EnclosureEnds(*entry);
    value = upper_limit ? lo : hi;
    if (!value && (entry->contains("lo") || entry->contains("hi"))) return "not finite";
  }
  std::string out;
  if (value) {
    out = Md((kind == "lower-limit" ? "≥ " : "≤ ") + FormatRounded(*value, upper_limit ? Rounding::kDown : Rounding::kUp));
    if (upper_limit && *value < 0) out += " (negative: no admissible value)";
  }
  if (!formula.empty()) out += (out.empty() ? "" : " = ") + Md(formula);
  return out;
}

}  // namespace

std::string RenderMarkdown(const json& result) {
  static const json kEmpty = json::object();
  const json& doc = result.is_object() ? result : kEmpty;
  std::string out = "# bounds-check report";
  const auto command = FindString(doc, "command");
  const std::string problem_name = ProblemName(doc);
  const auto name = problem_name.empty() ? std::nullopt : std::optional<std::string>(problem_name);
  const std::string method = MethodOf(doc);
  std::string sub;
  for (const auto& p : {command.value_or(""), name.value_or(""), method}) {
    if (!p.empty()) sub += (sub.empty() ? "" : " / ") + p;
  }
  if (!sub.empty()) out += ": " + Md(sub);
  out += "\n\n";
  if (!result.is_object()) out += "The result is not a JSON object; nothing to summarise.\n\n";

  const auto verdict = FindString(doc, "verdict");
  const json* reason = Find(doc, "reason");
  if (verdict || reason) {
    out += "**Verdict: " + Md(verdict.value_or("NO VERDICT")) + "**";
    if (reason && !(reason->is_string() && reason->get<std::string>().empty())) {
      out += " — " + Md(FormatScalar(*reason));
    }
    out += "\n\n";
  }

  if (const json* problem = Find(doc, "problem"); problem && problem->is_string()) {
    out += "## Problem\n\n- name: " + Md(*name) + "\n";
    if (!method.empty()) out += "- method: " + Md(method) + "\n";
    out += "\n";
  }
  if (const json* problem = Find(doc, "problem"); problem && problem->is_object()) {
    out += "## Problem\n\n";
    if (name) out += "- name: " + Md(*name) + "\n";
    for (const char* k : {"n", "m"}) {
      if (problem->contains(k)) out += "- " + std::string(k) + " = " + MdScalar((*problem)[k]) + "\n";
    }
    if (problem->contains("U")) out += "- U = " + Md(FormatBox((*problem)["U"])) + "\n";
    for (const char* k : {"S", "s"}) {
      if (problem->contains(k)) out += "- " + std::string(k) + " = " + MdInput((*problem)[k]) + "\n";
    }
    if (!method.empty()) out += "- method: " + Md(method) + "\n";
    if (auto d = FindString(*problem, "description")) {
      // The formulas, one per line, as an escaped block quote (no raw text reaches the output).
      out += "\n";
      std::size_t start = 0;
      while (start <= d->size()) {
        const std::size_t end = std::min(d->find('\n', start), d->size());
        out += "> " + Md(d->substr(start, end - start)) + "\n";
        start = end + 1;
      }
    }
    out += "\n";
  }
  if (const json* params = Find(doc, "parameters"); params && params->is_object() && !params->empty()) {
    out += "### Parameters\n\n" + Header({"parameter", "symbol", "value"});
    for (auto it = params->begin(); it != params->end(); ++it) {
      if (it.key() == "method") continue;
      // Inputs as typed; computed ones (ebar, qbar, a searched delta) as their enclosures.
      const std::string k = it.key();
      const bool typed_delta = k == "delta" && params->contains("delta_source") &&
                               ((*params)["delta_source"] == "user" || (*params)["delta_source"] == "problem default");
      const bool input = k == "S" || k == "s" || k == "ehat" || k == "qhat" || k == "r" || k == "alpha" || typed_delta;
      out += Row({Md(k), Md(TextSymbol(k)), input ? MdInput(it.value()) : MdScalar(it.value())});
    }
    out += "\n";
  }

  if (const json* q = Find(doc, "quantities"); q && q->is_object() && !q->empty()) {
    const std::string budget = BudgetSentence(doc);
    out += "## Certified quantities\n\nEnclosures rounded outward; the certified column is what "
           "the rigorous side proves." + (budget.empty() ? "" : " " + Md(budget)) + "\n\n" +
           Header({"quantity", "enclosure", "certified", "rigorous side", "witness", "stopped by"});
    std::vector<std::string> keys;
    for (const char* k : {"Lhat", "Sstar", "Sreach", "Lhatstar", "LipL", "Lipf", "Mtilde", "shat", "lhat", "sstar", "wbar"}) {
      if (q->contains(k)) keys.push_back(k);
    }
    for (auto it = q->begin(); it != q->end(); ++it) {
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) keys.push_back(it.key());
    }
    for (const auto& k : keys) {
      const json& e = (*q)[k];
      const auto lo = Num(e, "lo"), hi = Num(e, "hi");
      const std::string side = e.is_object() ? FindString(e, "rigorous_side").value_or("") : "";
      std::string certified;
      if ((side == "upper" || side == "hi") && hi) certified = "≤ " + FormatRounded(*hi, Rounding::kUp);
      if ((side == "lower" || side == "lo") && lo) certified = "≥ " + FormatRounded(*lo, Rounding::kDown);
      if ((side == "both" || side == "enclosure") && lo && hi) certified = "∈ " + FormatEnclosure(lo, hi);
      if (e.is_object() && e.contains("ok") && e["ok"] == false) certified = "not certified";
      if (certified.empty()) certified = "not certified";
      const std::string enclosure = (lo || hi) ? FormatEnclosure(lo, hi)
                                               : (AsNumber(e) ? FormatApprox(*AsNumber(e)) : "");
      const json* witness = e.is_object() && e.contains("witness") ? &e["witness"] : nullptr;
      const std::string stopped_by = e.is_object() ? FindString(e, "stopped_by").value_or("") : "";
      out += Row({Md(TextSymbol(k)), Md(enclosure), Md(certified), Md(side),
                  witness ? Md(FormatScalar(*witness)) : "", Md(stopped_by)});
    }
    out += "\n";
  }

  if (const json* bounds = Find(doc, "bounds"); bounds && bounds->is_object() && !bounds->empty()) {
    out += "## Table 1: as printed and as provable\n\nThe seed's formulas are not certified; upper "
           "limits are rounded down, lower limits up.\n\n" +
           Header({"method", "bound", "as printed (seed, not certified)", "provable", "errata"});
    for (auto m = bounds->begin(); m != bounds->end(); ++m) {
      if (!m.value().is_object()) continue;
      const json* paper = Find(m.value(), "paper");
      const json* provable = Find(m.value(), "provable");
      const json* rows = Find(m.value(), "rows");
      std::set<std::string> keys;
      std::vector<std::string> order;
      std::map<std::string, const json*> row_of;
      if (rows && rows->is_array()) {
        for (const json& r : *rows) {
          if (auto k = r.is_object() ? FindString(r, "key") : std::nullopt; k && keys.insert(*k).second) {
            order.push_back(*k);
            row_of[*k] = &r;
          }
        }
      }
      for (const json* side : {paper, provable}) {
        if (!side || !side->is_object()) continue;
        for (auto it = side->begin(); it != side->end(); ++it) {
          if (keys.insert(it.key()).second) order.push_back(it.key());
        }
      }
      for (const auto& k : order) {
        const json* row = row_of.count(k) ? row_of[k] : nullptr;
        auto cell = [&](const json* side, const char* row_key) -> const json* {
          if (row && row->contains(row_key)) return &(*row)[row_key];
          return side && side->is_object() && side->contains(k) ? &(*side)[k] : nullptr;
        };
        const std::string kind = row ? FindString(*row, "kind").value_or("") : "";
        std::string errata;
        if (row && row->contains("errata")) errata = Md(FormatVector((*row)["errata"]));
        out += Row({Md(m.key()), Md(TextSymbol(k)), MdBound(k, cell(paper, "paper"), kind),
                    MdBound(k, cell(provable, "provable"), kind), errata});
      }
      if (auto status = FindString(m.value(), "status"); status && !status->empty()) {
        out += Row({Md(m.key()), "status", Md(*status), Md(*status), ""});
      }
    }
    out += "\n";
  }
  if (const json* certified = Find(doc, "certified"); certified && certified->is_object() && !certified->empty()) {
    out += "Certified at:";
    for (auto it = certified->begin(); it != certified->end(); ++it) {
      out += " " + Md(TextSymbol(it.key())) + " = " + MdScalar(it.value()) + ";";
    }
    out.back() = '\n';
    out += "\n";
  }
  if (const json* errata = Find(doc, "errata"); errata && !errata->is_null() && !errata->empty()) {
    out += "### Errata\n\n";
    auto line = [&](const std::string& id, const json& e) {
      std::string text;
      if (e.is_object()) {
        for (const char* k : {"location", "where", "issue", "summary", "corrected", "correction", "effect"}) {
          if (e.contains(k)) text += (text.empty() ? "" : "; ") + std::string(k) + ": " + FormatScalar(e[k]);
        }
      } else {
        text = FormatScalar(e);
      }
      out += "- **" + Md(id) + "**" + (text.empty() ? "" : " " + Md(text)) + "\n";
    };
    if (errata->is_array()) {
      for (const json& e : *errata) {
        line(e.is_object() && e.contains("id") ? FormatScalar(e["id"]) : "", e);
      }
    } else if (errata->is_object()) {
      for (auto it = errata->begin(); it != errata->end(); ++it) line(it.key(), it.value());
    }
    out += "\n";
  }

  if (const json* samples = Find(doc, "decay_samples"); samples && samples->is_array() && !samples->empty()) {
    std::optional<double> min_w;
    std::size_t n = 0;
    for (const json& s : *samples) {
      if (auto w = Num(s, "w"); w && std::isfinite(*w)) {
        min_w = min_w ? std::min(*min_w, *w) : *w;
        ++n;
      }
    }
    out += "## Decay margin\n\n- " + std::to_string(n) + " sampled states on the annulus";
    if (min_w) out += "; smallest sampled w = " + Md(FormatApprox(*min_w));
    if (auto wbar = FindNumber(doc, "quantities.wbar.lo")) {
      out += "; certified w̄ ≥ " + Md(FormatRounded(*wbar, Rounding::kDown));
    }
    out += "\n\n";
  }
  if (const json* certs = Find(doc, "certificates"); certs && certs->is_array() && !certs->empty()) {
    // Generic over ConstructionResult: a new construction needs no code here.
    out += "## Constructions\n\n";
    if (auto chosen = FindString(doc, "chosen")) out += "The verdict is that of " + Md(*chosen) + ".\n\n";
    out += Header({"construction", "verdict", "reason", "δ", "ē", "q̄", "S", "s", "c", "ℓ"});
    const auto cell = [](const json& c, const char* path) {
      const json* v = Find(c, path);
      return v && !v->is_null() ? MdScalar(*v) : std::string("—");
    };
    for (const json& c : *certs)
      out += Row({cell(c, "construction"), cell(c, "verdict"), cell(c, "reason"), cell(c, "delta"), cell(c, "ebar"),
                  cell(c, "qbar"), cell(c, "region.S"), cell(c, "region.s"), cell(c, "region.c"),
                  cell(c, "region.ell")});
    out += "\n";
  }
  if (const json* cex = Find(doc, "counterexample"); cex && !cex->is_null()) {
    out += "## Counterexample\n\n";
    std::vector<std::string> lines;
    Flatten(*cex, cex->is_object() ? "" : "counterexample", lines);
    for (const auto& l : lines) out += l + "\n";
    out += "\n";
  }

  if (const json* checks = Find(doc, "checks"); checks && checks->is_array() && !checks->empty()) {
    out += "## Lemma checks\n\nSampled evidence, not proofs.\n\n" +
           Header({"check", "version", "samples", "violations", "min slack", "witness", "status"});
    for (const json& c : *checks) {
      auto get = [&](const char* k) { return c.is_object() && c.contains(k) ? MdScalar(c[k]) : ""; };
      std::string status = get("status");
      if (status == "not-checked" && !get("status_reason").empty()) status += ": " + get("status_reason");
      out += Row({get("name"), get("version"), get("samples"), get("violations"), get("min_slack"), get("witness"), status});
    }
    out += "\n";
  }

  {
    std::string sim;
    for (const char* k : {"M", "D", "seconds_per_run", "runs"}) {
      const json* v = Find(doc, k);
      if (!v) continue;
      sim += "- " + std::string(k) + " = " + (v->is_array() ? std::to_string(v->size()) : MdScalar(*v)) + "\n";
    }
    if (const json* curves = Find(doc, "curves"); curves && !curves->empty()) {
      const std::size_t n = curves->is_object() && curves->contains("t") ? 1 : curves->size();
      sim += "- " + std::to_string(n) +
             " curves of ‖mean x(t)‖ and std over time: plotted in the HTML report\n";
    }
    if (!sim.empty()) out += "## Simulation\n\n" + sim + "\n";
  }

  const auto setup_line = [](const json* setup) -> std::string {
    if (!setup || !setup->is_object()) return "";
    auto get = [&](const char* k) { return setup->contains(k) ? MdScalar((*setup)[k]) : std::string("?"); };
    return "Setup **" + get("name") + "** (`" + get("canonical") + "`): " + get("description") + ".\n\n";
  };
  const auto cell_table = [](const json& cells) {
    std::string t = Header({"method", "δ", "ē", "q̄", "M", "paper M", "D", "paper D"});
    for (const json& c : cells) {
      auto get = [&](const char* k) { return c.is_object() && c.contains(k) ? MdScalar(c[k]) : ""; };
      t += Row({get("method"), get("delta"), get("ebar"), get("qbar"), get("M"), get("paper_M"),
                get("D"), get("paper_D")});
    }
    return t + "\n";
  };
  if (const json* cells = Find(doc, "cells"); cells && cells->is_array() && !cells->empty()) {
    out += "## Reproduction (ours beside the paper's Tables 3 and 4)\n\n" + setup_line(Find(doc, "setup")) +
           cell_table(*cells);
  }
  if (const json* fit = Find(doc, "fit"); fit && fit->is_object()) {
    out += "### Fit of the candidate setups to the paper's Tables 3/4\n\n";
    if (const json* note = Find(*fit, "note")) out += MdScalar(*note) + ".\n\n";
    if (const json* candidates = Find(*fit, "candidates"); candidates && candidates->is_array()) {
      out += Header({"setup", "median rel. error M", "median rel. error D", "score", "claims holding"});
      for (std::size_t i = 0; i < candidates->size() && i < 16; ++i) {
        const json& c = (*candidates)[i];
        auto get = [&](const char* k) { return c.is_object() && c.contains(k) ? MdScalar(c[k]) : ""; };
        out += Row({get("setup"), get("median_rel_error_M"), get("median_rel_error_D"), get("score"),
                    get("claims_holding") + " of " + get("claims")});
      }
      out += "\n";
    }
    if (const json* best = Find(*fit, "best_cells"); best && best->is_array() && !best->empty())
      out += "### Tables 3/4 under the best-fitting setup\n\n" + setup_line(Find(*fit, "best_setup")) +
             cell_table(*best);
  }
  for (const char* k : {"table2", "claims"}) {
    const json* v = Find(doc, k);
    if (!v || v->is_null()) continue;
    out += std::string("### ") + (std::string(k) == "table2" ? "Table 2 (computation times)" : "Claims") + "\n\n";
    std::vector<std::string> lines;
    Flatten(*v, k, lines);
    for (const auto& l : lines) out += l + "\n";
    out += "\n";
  }

  if (const json* prov = Find(doc, "provenance"); prov && !prov->is_null()) {
    out += "## Provenance\n\n";
    std::vector<std::string> lines;
    if (const json* v = Find(doc, "schema_version")) lines.push_back("- schema_version: " + MdScalar(*v));
    Flatten(*prov, "", lines);
    for (const auto& l : lines) out += l + "\n";
    out += "\n";
  }
  out += "The HTML report beside this file has the plots; the JSON result holds every number exactly.\n";
  return out;
}

}  // namespace fbv::reports

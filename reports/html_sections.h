#pragma once
/// @file
/// The sections of the HTML report, one function each, in reader order. Each returns "" when
/// the document has nothing for it, so a partial document renders what it has. RenderHtml
/// (reports/report.h) puts them together; they are exposed for tests.
///
/// Identifiers in the output (stable, for tests and links): section ids "problem", "verdict",
/// "constructions", "quantities", "table1", "radii", "decay", "checks", "simulation", "reproduction",
/// "provenance", "other"; svg ids "radii-svg", "decay-svg", "sim-overview-svg", "sim-<k>-svg".

#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace fbv::reports {

/// Top-level keys the dedicated sections render; everything else goes to the "other" section.
const std::set<std::string>& RenderedTopLevelKeys();

/// The problem: f, L, w, U, S, s as formulas, the method's control law and the parameters.
std::string HtmlProblemSection(const nlohmann::json& doc);
/// The verdict banner (CERTIFIED / REFUTED / INCONCLUSIVE or the command's own verdict) and reason.
std::string HtmlVerdictSection(const nlohmann::json& doc);
/// Every construction run (`certificates`), side by side, then one block each (claim,
/// controller, counterexample, budget, quantities, findings not certified), rendered from the
/// generic entry so that a new construction needs no report code.
std::string HtmlConstructionsSection(const nlohmann::json& doc);
/// The certified quantities: enclosure, certified statement, rigorous side, witness.
std::string HtmlQuantitiesSection(const nlohmann::json& doc);
/// One sentence on the budget of a main-job document ("budget"): which budget was set, the
/// searches the clock stopped and whether the numbers are reproducible; "" without "budget".
std::string BudgetSentence(const nlohmann::json& doc);
/// Table 1 as printed in the seed and as provable, with the errata.
std::string HtmlTable1Section(const nlohmann::json& doc);
/// The radii picture (S, S*, s, ŝ, s*, annulus).
std::string HtmlRadiiSection(const nlohmann::json& doc);
/// Sampled decay w(x) against ‖x‖ with the certified w̄ and the counterexample.
std::string HtmlDecaySection(const nlohmann::json& doc);
/// The lemma-check table of a verify run.
std::string HtmlChecksSection(const nlohmann::json& doc);
/// Simulation statistics and the |mean| ± std curves over time.
std::string HtmlSimulationSection(const nlohmann::json& doc);
/// The reproduction tables beside the paper's, Table 2 and the claims.
std::string HtmlReproductionSection(const nlohmann::json& doc);
/// Provenance: version, commit, command line, seeds, tolerances, budgets, machine, phase times.
std::string HtmlProvenanceSection(const nlohmann::json& doc);
/// Every top-level key no other section renders, shown generically.
std::string HtmlOtherSection(const nlohmann::json& doc);

/// A JSON value as HTML: scalars escaped, arrays of objects as tables, objects as key/value
/// tables (nested up to a depth limit, long arrays truncated with a note). Numbers lossless.
std::string HtmlJsonValue(const nlohmann::json& value, int depth = 0);

/// The HTML name of a theory symbol key ("LipL" -> "Lip<sub>L</sub>"); unknown keys escaped.
std::string HtmlSymbol(const std::string& key);
/// The plain-text (Unicode) name of a theory symbol key ("wbar" -> "w̄").
std::string TextSymbol(const std::string& key);
/// The short definition of a pipeline quantity (docs/theory.md 2.2), or "" when unknown.
std::string QuantityDefinition(const std::string& key);

/// The problem name of a document: "problem" when it is a string, else "problem.name".
std::string ProblemName(const nlohmann::json& doc);

/// The method key of a document ("obc", "dia", "infc"), from "method" or "parameters.method".
std::string MethodOf(const nlohmann::json& doc);

}  // namespace fbv::reports

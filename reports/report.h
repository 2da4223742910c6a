#pragma once
/// @file
/// Certification reports rendered from a result JSON document (the same document `--json`
/// writes): a self-contained HTML file (inline SVG plots, no network access) and a Markdown
/// summary beside it.

#include <nlohmann/json.hpp>
#include <string>

namespace fbv::bounds {
class Problem;
}

namespace fbv::reports {

/// Writes `html_path` and, beside it, the Markdown summary (MarkdownPathFor(html_path)).
/// `result` is a result document of any command (main job, verify, simulate, reproduce); its
/// "command" key says which. A certify document without "decay_samples" whose problem is a
/// built-in (clf::BuiltinProblemNames) gets them via AddDecaySamples for the plot; for problem
/// files, call AddDecaySamples with the problem before. Throws bounds::OutputError when a file
/// cannot be created or written, bounds::UsageError when `html_path` ends in .md.
void WriteReportFiles(const nlohmann::json& result, const std::string& html_path);

/// The HTML text of the report (deterministic for a given result): one self-contained file,
/// inline CSS and SVG, no scripts, a Content-Security-Policy that forbids every external load.
/// Sections the document has no data for are left out; a non-object result renders a notice.
std::string RenderHtml(const nlohmann::json& result);

/// The Markdown text of the summary (deterministic for a given result).
std::string RenderMarkdown(const nlohmann::json& result);

/// The Markdown path WriteReportFiles uses for `html_path`: its extension replaced by .md
/// ("out/report.html" -> "out/report.md"), or .md appended when it has none.
std::string MarkdownPathFor(const std::string& html_path);

/// Adds "decay_samples" [{norm, w}] to a certify document that has none, for the decay plot:
/// w(x) = verify::PointwiseDecay at `count` states on the annulus sstar.lo/2 <= |x| <= Rc
/// (parameters.Rc, else quantities.Rc.hi or Sstar.hi), radii evenly spaced, directions from a
/// fixed-seed Gaussian (deterministic). Double arithmetic: an illustration, never evidence for the
/// certificate (the caption says so). Does nothing when the radii are missing or not finite.
void AddDecaySamples(nlohmann::json& doc, const bounds::Problem& problem, int count = 300);

/// Parses a saved result document. Throws bounds::InputError "FILE:LINE:COL: invalid JSON: ..."
/// for malformed JSON, and "FILE: ..." when the file cannot be read or the document is not a
/// JSON object with a string "command".
nlohmann::json ReadResultFile(const std::string& path);

}  // namespace fbv::reports

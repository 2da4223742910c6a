#pragma once
/// @file
/// Certification reports rendered from a result JSON document (the same document `--json`
/// writes): a self-contained HTML file (inline SVG plots, no network access) and a Markdown
/// summary beside it.

#include <nlohmann/json.hpp>
#include <string>

namespace fbv::reports {

/// Writes `html_path` and, beside it, the Markdown summary (same path with extension .md).
/// `result` is a result document of any command (main job, verify, simulate, reproduce); its
/// "command" key says which. Throws std::runtime_error when a file cannot be written.
void WriteReportFiles(const nlohmann::json& result, const std::string& html_path);

/// The HTML text of the report (deterministic for a given result).
std::string RenderHtml(const nlohmann::json& result);

/// The Markdown text of the summary (deterministic for a given result).
std::string RenderMarkdown(const nlohmann::json& result);

}  // namespace fbv::reports

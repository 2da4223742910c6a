#include "reports/report.h"

#include <fstream>
#include <stdexcept>

namespace fbv::reports {

// Minimal renderer until the full report lands (issue 5).
std::string RenderHtml(const nlohmann::json& result) {
  return "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>bounds-check report</title>"
         "</head><body><pre>" + result.dump(2) + "</pre></body></html>\n";
}

std::string RenderMarkdown(const nlohmann::json& result) {
  return "# bounds-check report\n\n```json\n" + result.dump(2) + "\n```\n";
}

void WriteReportFiles(const nlohmann::json& result, const std::string& html_path) {
  std::ofstream html(html_path);
  if (!html) throw std::runtime_error("cannot write " + html_path);
  html << RenderHtml(result);
  std::string md_path = html_path;
  const auto dot = md_path.rfind('.');
  md_path = (dot == std::string::npos ? md_path : md_path.substr(0, dot)) + ".md";
  std::ofstream md(md_path);
  if (!md) throw std::runtime_error("cannot write " + md_path);
  md << RenderMarkdown(result);
}

}  // namespace fbv::reports

// `bounds-check report RESULT.json [-o FILE.html]`: renders a saved result document (of any
// command) as the self-contained HTML report plus the Markdown summary beside it.
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "bounds/errors.h"
#include "cli/command.h"
#include "cli/output.h"
#include "reports/report.h"

namespace fbv::cli {
namespace {

struct ReportOptions {
  std::string result_path;
  std::string output_path;  // default: the result path with extension .html
  bool quiet = false;
  int threads = 1;  ///< --threads (rendering is one thread: accepted for uniformity)
};

std::string DefaultOutput(const std::string& result_path) {
  std::string md = reports::MarkdownPathFor(result_path);  // "x.json" -> "x.md"
  return md.substr(0, md.size() - 3) + ".html";
}

int RunReport(const ReportOptions& options) {
  const nlohmann::json result = reports::ReadResultFile(options.result_path);  // InputError -> 65
  const std::string html = options.output_path.empty() ? DefaultOutput(options.result_path)
                                                       : options.output_path;
  // Neither the HTML file nor the .md beside it may be the result file; both must be writable.
  CheckOutputPaths("", "", "report -o", html, options.result_path);
  reports::WriteReportFiles(result, html);  // OutputError -> 73
  if (!options.quiet) {
    std::cerr << "bounds-check: wrote " << html << " and " << reports::MarkdownPathFor(html) << "\n";
  }
  return kExitCertified;  // a rendering command has no verdict of its own
}

const bool kRegistered = Register([](CLI::App& root, Dispatch& dispatch) {
  auto options = std::make_shared<ReportOptions>();
  auto* sub = root.add_subcommand(
      "report", "Render a saved result JSON (of the main job, verify, simulate or reproduce) as a "
                "self-contained HTML report plus a Markdown summary beside it");
  sub->add_option("result", options->result_path, "Result JSON written with --json")
      ->required();
  sub->add_option("-o,--output", options->output_path,
                  "HTML file to write; the .md summary goes beside it (default: RESULT with .html)");
  sub->add_flag("-q,--quiet", options->quiet, "Do not print the names of the written files");
  AddThreadsOption(sub, &options->threads, "accepted as on every command; rendering uses one thread");
  dispatch.OnSubcommand(sub, [options] { return RunReport(*options); });
});

}  // namespace
}  // namespace fbv::cli

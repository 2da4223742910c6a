#include "cli/output.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "bounds/errors.h"
#include "reports/report.h"

namespace fbv::cli {

namespace fs = std::filesystem;

void CheckWritable(const std::string& option, const std::string& path, bool stdout_allowed) {
  if (path.empty()) throw bounds::UsageError(option + ": expected a file name, got ''");
  if (path == "-") {
    if (stdout_allowed) return;
    throw bounds::UsageError(option + ": '-' (stdout) is not supported here; give a file name");
  }
  const auto fail = [&](const std::string& reason) {
    throw bounds::OutputError(option + ": cannot create " + path + ": " + reason);
  };
  std::error_code ec;
  const fs::path file(path);
  const fs::file_status status = fs::status(file, ec);
  if (fs::exists(status)) {
    if (fs::is_directory(status)) fail("it is a directory");
    if (access(path.c_str(), W_OK) != 0) fail(std::strerror(errno));
    return;
  }
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const fs::file_status dir_status = fs::status(dir, ec);
  if (!fs::exists(dir_status)) fail("no such directory " + dir.string());
  if (!fs::is_directory(dir_status)) fail(dir.string() + " is not a directory");
  if (access(dir.c_str(), W_OK | X_OK) != 0)
    fail("directory " + dir.string() + ": " + std::strerror(errno));
}

void CheckOutputPaths(const std::string& json_option, const std::string& json_path,
                      const std::string& report_option, const std::string& report_path,
                      const std::string& input_path) {
  std::vector<std::pair<std::string, std::string>> files;  // (what it is, path)
  if (!input_path.empty()) files.emplace_back("the input file", input_path);
  if (!json_path.empty()) {
    CheckWritable(json_option, json_path, true);
    if (json_path != "-") files.emplace_back(json_option, json_path);
  }
  if (!report_path.empty()) {
    CheckWritable(report_option, report_path, false);
    const std::string md = reports::MarkdownPathFor(report_path);
    if (md == report_path)
      throw bounds::UsageError(report_option + ": " + report_path + " ends in .md; give FILE.html");
    const std::string md_option = report_option + " (the Markdown summary beside it)";
    CheckWritable(md_option, md, false);
    files.emplace_back(report_option, report_path);
    files.emplace_back(md_option, md);
  }
  const auto same = [](const std::string& a, const std::string& b) {
    std::error_code ec_a, ec_b;
    const fs::path ca = fs::weakly_canonical(a, ec_a), cb = fs::weakly_canonical(b, ec_b);
    return ec_a || ec_b ? a == b : ca == cb;
  };
  for (std::size_t i = 0; i < files.size(); ++i)
    for (std::size_t j = i + 1; j < files.size(); ++j)
      if (same(files[i].second, files[j].second))
        throw bounds::UsageError(files[j].first + ": " + files[j].second + " is also " +
                                 files[i].first + "; one would overwrite the other");
}

std::ostream& TextStream(const std::string& json_path) {
  return json_path == "-" ? std::cerr : std::cout;
}

namespace {

/// The finite number `text` spells in full (strtod syntax), or NaN.
double ParseFinite(const std::string& text) {
  if (text.empty()) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nan("");
  return v;
}

/// A finite number for which `in_range` holds; the messages say "must be " + description.
CLI::Validator NumberCheck(const std::string& description, std::function<bool(double)> in_range) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const double v = ParseFinite(text);
        if (std::isnan(v))
          return "expected a finite number " + description + ", got '" + text + "'";
        if (!in_range(v)) return "must be " + description + ", got " + text;
        return "";
      },
      description);
}

}  // namespace

CLI::Validator PositiveNumber() {
  return NumberCheck("> 0", [](double v) { return v > 0.0; });
}

CLI::Validator NonNegativeNumber() {
  return NumberCheck(">= 0", [](double v) { return v >= 0.0; });
}

CLI::Validator NumberBetween(double lower, double upper) {
  std::ostringstream description;
  description << "in (" << lower << ", " << upper << ")";
  return NumberCheck(description.str(), [=](double v) { return lower < v && v < upper; });
}

CLI::Validator IntegerBetween(long long lower, long long upper) {
  const std::string description =
      "an integer in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::size_t sign = text.rfind('-', 0) == 0 ? 1 : 0;
        const bool digits =
            text.size() > sign && text.find_first_not_of("0123456789", sign) == std::string::npos;
        errno = 0;
        const long long v = digits ? std::strtoll(text.c_str(), nullptr, 10) : 0;
        if (!digits || errno == ERANGE) return "expected " + description + ", got '" + text + "'";
        if (v < lower || v > upper) return "must be " + description + ", got " + text;
        return "";
      },
      "in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]");
}

CLI::Validator UnsignedInteger() {
  const std::string description =
      "an integer in [0, " + std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const bool digits =
            !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        if (digits) std::strtoull(text.c_str(), nullptr, 10);
        if (!digits || errno == ERANGE) return "expected " + description + ", got '" + text + "'";
        return "";
      },
      ">= 0");
}

CLI::Option* AddThreadsOption(CLI::App* sub, int* threads, const std::string& meaning) {
  return sub->add_option("--threads", *threads, "worker threads N >= 1 (" + meaning + ")")
      ->check(IntegerBetween(1, kMaxThreads));
}

CLI::Option* AddRadiusOption(CLI::App* sub, const std::string& name, std::string* text, const std::string& help) {
  return sub->add_option(name, *text, help)->check(PositiveNumber());
}

double NearestOf(const std::string& text) {
  if (text.empty()) return 0.0;
  return std::strtod(text.c_str(), nullptr);
}

std::string HelpHint(const CLI::App& app, int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i] == nullptr ? "" : argv[i];
    if (a.empty() || a[0] == '-') continue;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      if (sub->get_name() == a) return "Try 'bounds-check " + a + " --help'.";
  }
  return "Try 'bounds-check --help'.";
}

}  // namespace fbv::cli

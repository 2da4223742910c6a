// `bounds-check eval`: L, its minimisers, the decay rate w and a minimising u at a point, or a
// rigorous enclosure of L over a box.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bounds/decay.h"
#include "bounds/errors.h"
#include "bounds/float_io.h"
#include "clf/registry.h"
#include "cli/command.h"
#include "cli/output.h"
#include "reports/eval_json.h"

namespace fbv::cli {

namespace {

struct EvalOptions {
  std::string problem;
  std::string x;
  std::string box;
  std::string json;
  bool quiet = false;
  int threads = 1;  ///< --threads (eval is one evaluation: accepted for uniformity, one thread)
  CLI::App* sub = nullptr;
};

/// Lossless double for JSON (%.17g; NaN and infinities as null).
std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string NumList(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num(v[i]);
  return s + "]";
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

double ParseDouble(const std::string& text, const std::string& what) {
  const std::string t = Trim(text);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
    throw bounds::UsageError(what + ": expected a finite number, got '" + text + "'");
  return v;
}

/// Outward enclosure of a decimal (so that "0.1" means the real number 1/10).
bounds::Interval ParseEnclosed(const std::string& text, const std::string& what) {
  ParseDouble(text, what);
  const auto v = bounds::ParseEnclosure(Trim(text));
  if (!v || !bounds::IsFinite(*v))
    throw bounds::UsageError(what + ": expected a finite number, got '" + text + "'");
  return *v;
}

bounds::Vec ParsePoint(const std::string& text, const bounds::Problem& p) {
  const std::string where = "eval --problem " + p.name() + " --x";
  const std::vector<std::string> parts = Split(text, ',');
  if (static_cast<int>(parts.size()) != p.n())
    throw bounds::UsageError(where + ": problem '" + p.name() + "' has state dimension " + std::to_string(p.n()) +
                             ", got " + std::to_string(parts.size()) + " components in '" + text + "'");
  bounds::Vec x(p.n());
  for (int i = 0; i < p.n(); ++i) x[i] = ParseDouble(parts[i], where + " component " + std::to_string(i + 1));
  return x;
}

bounds::IVec ParseBox(const std::string& text, const bounds::Problem& p) {
  const std::string where = "eval --problem " + p.name() + " --box";
  const std::vector<std::string> parts = Split(text, ',');
  if (static_cast<int>(parts.size()) != p.n())
    throw bounds::UsageError(where + ": problem '" + p.name() + "' has state dimension " + std::to_string(p.n()) +
                             ", got " + std::to_string(parts.size()) + " components in '" + text + "'");
  bounds::IVec box(p.n());
  for (int i = 0; i < p.n(); ++i) {
    const std::string what = where + " component " + std::to_string(i + 1);
    const std::vector<std::string> ends = Split(parts[i], ':');
    if (ends.size() > 2) throw bounds::UsageError(what + ": expected lo:hi, got '" + parts[i] + "'");
    const bounds::Interval lo = ParseEnclosed(ends[0], what);
    const bounds::Interval hi = ends.size() == 2 ? ParseEnclosed(ends[1], what) : lo;
    if (!(lo.lower() <= hi.upper()) || ParseDouble(ends[0], what) > ParseDouble(ends.back(), what))
      throw bounds::UsageError(what + ": lower end above upper end in '" + parts[i] + "'");
    box[i] = bounds::Interval(lo.lower(), hi.upper());
  }
  return box;
}

void Emit(const std::string& json, const std::string& summary, const std::string& path,
          bool quiet) {
  if (path.empty()) {
    if (!quiet) std::cout << summary;
  } else if (path == "-") {
    std::cout << json;
  } else {
    std::ofstream f(path);
    if (!f) throw bounds::OutputError("eval --json: cannot create " + path);
    f << json;
    f.close();
    if (!f) throw bounds::OutputError("eval --json: cannot write " + path);
  }
}

int RunEval(const EvalOptions& o) {
  if (!o.json.empty()) CheckWritable("eval --json", o.json, true);
  const std::unique_ptr<bounds::Problem> p = clf::MakeProblem(o.problem);
  if (o.sub != nullptr && !o.sub->remaining().empty())
    throw bounds::UsageError("eval --problem " + p->name() + ": unexpected argument '" + o.sub->remaining().front() + "'");
  if (o.x.empty() == o.box.empty())
    throw bounds::UsageError("eval --problem " + p->name() + ": give exactly one of --x and --box");

  std::ostringstream js, txt;
  if (!o.x.empty()) {
    const bounds::Vec x = ParsePoint(o.x, *p);
    const reports::PointEvaluation e = reports::EvaluatePoint(*p, x);
    const bounds::DecayPoint& d = e.decay;
    const bool degenerate = e.lambda_degenerate;
    std::vector<double> xs(x.data(), x.data() + x.size()), us(d.u.data(), d.u.data() + d.u.size());
    js << reports::PointEvaluationJson(*p, e).dump(2) << "\n";
    txt.precision(17);
    txt << "problem " << p->name() << ", x = " << NumList(xs) << "\n  L(x) = " << Num(d.clf.value) << "\n  lambda minimisers: "
        << (d.clf.lambda_minimizers.empty() ? "(not a min-type CLF)" : NumList(d.clf.lambda_minimizers))
        << (degenerate ? "  (degenerate: G is constant in lambda; representatives shown)" : "") << "\n  w(x) = "
        << Num(d.w) << " (decay rate -min_u D_f L, " << (d.exact ? "exact over U" : "candidate inputs only")
        << ")\n  minimising u = " << NumList(us) << "\n";
    Emit(js.str(), txt.str(), o.json, o.quiet);
    return std::isfinite(d.clf.value) ? kExitCertified : kExitInconclusive;
  }
  const bounds::IVec box = ParseBox(o.box, *p);
  const bounds::Interval L = p->EncloseL(box);
  const bool ok = bounds::IsFinite(L);
  js << reports::BoxEvaluationJson(*p, box, L).dump(2) << "\n";
  txt << "problem " << p->name() << ", rigorous enclosure of L over the box\n  L in [" << Num(L.lower()) << ", "
      << Num(L.upper()) << "]" << (ok ? "" : "  (not finite: no enclosure)") << "\n";
  Emit(js.str(), txt.str(), o.json, o.quiet);
  return ok ? kExitCertified : kExitInconclusive;
}

const bool kRegistered = Register([](CLI::App& root, Dispatch& d) {
  auto* sub = root.add_subcommand("eval", "Evaluate L, its lambda minimisers, the decay rate w and a minimising u "
                                          "at a point (--x), or enclose L rigorously over a box (--box)");
  auto opts = std::make_shared<EvalOptions>();
  opts->sub = sub;
  sub->allow_extras();
  sub->add_option("--problem", opts->problem, "built-in problem (endi, ni, e1 ... e5) or problem file *.yaml")->required();
  sub->add_option("--x", opts->x, "state \"x1,...,xn\" (double evaluation)");
  sub->add_option("--box", opts->box, "box \"lo1:hi1,...,lon:hin\" (decimal ends enclosed outward)");
  sub->add_option("--json", opts->json, "write JSON to FILE ('-' for stdout); default: a readable summary");
  sub->add_flag("-q,--quiet", opts->quiet,
                "no summary on stdout (the exit code says whether L is finite); eval is quick and "
                "shows no progress");
  AddThreadsOption(sub, &opts->threads, "accepted as on every command; eval evaluates on one thread");
  d.OnSubcommand(sub, [opts] { return RunEval(*opts); });
});

}  // namespace

}  // namespace fbv::cli

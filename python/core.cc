// bounds_check._core: the pybind11 layer over the C++ libraries (docs/python.md). Every result
// is the document the CLI's --json writes (the same reports/ writers), returned as JSON text; the
// Python package (python/bounds_check/) wraps it in result objects. Long computations release
// the GIL and stop on Ctrl-C through bounds::Progress::Options::cancel.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Python.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bounds/certify.h"
#include "bounds/errors.h"
#include "bounds/float_io.h"
#include "bounds/interval.h"
#include "bounds/progress.h"
#include "bounds/version.h"
#include "clf/problem_file.h"
#include "clf/registry.h"
#include "reports/certification_json.h"
#include "reports/eval_json.h"
#include "reports/provenance.h"
#include "reports/report.h"
#include "reports/verify_json.h"
#include "verify/constants_choice.h"
#include "verify/lemma_checks.h"
#include "verify/simulate.h"

namespace py = pybind11;

namespace fbv::python {

namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// A loaded problem, shared between Python objects.
struct ProblemHandle {
  std::shared_ptr<const bounds::Problem> problem;
};

/// A quiet Progress whose cancel callback runs the Python signal handlers (Ctrl-C raises
/// KeyboardInterrupt there, and the run stops with bounds::Cancelled). The callback takes the
/// GIL; the computation runs without it.
bounds::Progress::Options InterruptibleProgress() {
  bounds::Progress::Options o;
  o.quiet = true;
  o.cancel = [] {
    py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  };
  return o;
}

/// Throws bounds::Cancelled when Python has a pending signal (Ctrl-C): the poll of simulate and
/// of the lemma checks, called on the thread that released the GIL.
void PollInterrupt() {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw bounds::Cancelled();
}

/// An interval parameter: float/int (the exact double), str (the decimal's outward enclosure, as
/// on the command line), or an object with numerator/denominator (fractions.Fraction,
/// sympy.Rational: the enclosure of the quotient).
bounds::Interval ToInterval(const py::handle& v, const std::string& what) {
  if (py::isinstance<py::str>(v)) {
    const std::string text = py::cast<std::string>(v);
    auto x = bounds::ParseEnclosure(text);
    if (!x || !bounds::IsFinite(*x))
      throw bounds::UsageError(what + ": expected a finite decimal number, got '" + text + "'");
    return *x;
  }
  if (py::hasattr(v, "numerator") && py::hasattr(v, "denominator") && !py::isinstance<py::float_>(v)) {
    const std::string num = py::cast<std::string>(v.attr("numerator").attr("__str__")());
    const std::string den = py::cast<std::string>(v.attr("denominator").attr("__str__")());
    const auto p = bounds::ParseEnclosure(num);
    const auto q = bounds::ParseEnclosure(den);
    if (!p || !q) throw bounds::UsageError(what + ": cannot enclose " + py::cast<std::string>(py::repr(v)));
    const bounds::Interval x = *p / *q;
    if (!bounds::IsFinite(x)) throw bounds::UsageError(what + ": expected a finite number");
    return x;
  }
  const double d = py::cast<double>(v);
  if (!std::isfinite(d)) throw bounds::UsageError(what + ": expected a finite number, got " + std::to_string(d));
  return bounds::Interval(d);
}

std::optional<bounds::Interval> OptionalInterval(const py::object& v, const std::string& what) {
  if (v.is_none()) return std::nullopt;
  return ToInterval(v, what);
}

bounds::Vec ToVec(const py::array_t<double, py::array::c_style | py::array::forcecast>& a, int n,
                  const std::string& what) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw bounds::UsageError(what + ": expected a vector of dimension " + std::to_string(n) + ", got shape (" +
                             [&] {
                               std::string s;
                               for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
                               return s + (a.ndim() == 1 ? "," : "");
                             }() + ")");
  bounds::Vec x(n);
  for (int i = 0; i < n; ++i) {
    x[i] = a.at(i);
    if (!std::isfinite(x[i])) throw bounds::UsageError(what + ": component " + std::to_string(i + 1) + " is not finite");
  }
  return x;
}

py::array_t<double> ToArray(const bounds::Vec& v) {
  py::array_t<double> a(v.size());
  for (int i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
  return a;
}

/// The names of the capabilities a problem has (bounds/problem.h), found by type.
std::vector<std::string> Capabilities(const bounds::Problem& p) {
  std::vector<std::string> out;
  if (bounds::FindCapability<bounds::ExactFlow>(p)) out.push_back("exact_flow");
  if (bounds::FindCapability<bounds::ControlAffine>(p)) out.push_back("control_affine");
  if (bounds::FindCapability<bounds::JacobianFuEnclosure>(p)) out.push_back("jacobian_fu");
  if (bounds::FindCapability<bounds::ClfHessian>(p)) out.push_back("hessian");
  if (bounds::FindCapability<bounds::GradientNormEnclosure>(p)) out.push_back("gradient_norm");
  if (bounds::FindCapability<bounds::DecayRateFeedback>(p)) out.push_back("decay_rate_feedback");
  if (bounds::FindCapability<bounds::FiniteStepRateBound>(p)) out.push_back("finite_step_rate");
  return out;
}

std::string Dump(const nlohmann::json& j) { return j.dump(2) + "\n"; }

ProblemHandle Load(const std::string& name_or_path) {
  return {std::shared_ptr<const bounds::Problem>(clf::MakeProblem(name_or_path))};
}

ProblemHandle LoadText(const std::string& text, const std::string& path) {
  return {std::shared_ptr<const bounds::Problem>(clf::LoadProblemText(text, path))};
}

/// The main job (cli/check_command.cc): Certify or FindS, then CertificationJson / FindSJson.
/// Returns the result document as JSON text.
std::string CertifyJson(const ProblemHandle& h, const std::string& method, const py::object& S,
                        const py::object& s, const py::object& ehat, const py::object& qhat,
                        const py::object& delta, const py::object& r, const py::object& alpha,
                        const py::object& margin, double tol, double budget_seconds, bool parallel,
                        bool find_S, double find_S_budget_seconds, const std::string& command_line,
                        const std::string& construction) {
  const auto t0 = Clock::now();
  bounds::CertifyOptions co;
  co.method = method;
  co.construction = construction;
  co.S = OptionalInterval(S, "S");
  co.s = OptionalInterval(s, "s");
  co.ehat = OptionalInterval(ehat, "ehat");
  co.qhat = OptionalInterval(qhat, "qhat");
  co.delta = OptionalInterval(delta, "delta");
  co.r = OptionalInterval(r, "r");
  co.alpha = OptionalInterval(alpha, "alpha");
  if (auto m = OptionalInterval(margin, "margin")) co.margin = m->upper();
  co.tol = tol;
  co.budget_seconds = budget_seconds;
  co.parallel = parallel;
  if (auto msg = co.Validate()) throw bounds::UsageError(*msg);
  reports::Provenance pv;
  pv.command_line = command_line;
  pv.budget_seconds = budget_seconds;
  pv.tolerances["rel_tol"] = tol;
  pv.budgets["max_boxes_per_search"] = bounds::QuantityOptions{}.max_boxes;
  pv.budgets["threads"] = parallel ? std::max(1u, std::thread::hardware_concurrency()) : 1u;
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    bounds::Progress progress(InterruptibleProgress());
    co.progress = &progress;
    if (find_S) {
      pv.find_S_budget_seconds = find_S_budget_seconds;
      const bounds::FindSResult fs = bounds::FindS(*h.problem, co, find_S_budget_seconds);
      pv.phases.emplace_back("find-S", fs.seconds);
      pv.wall_seconds = Since(t0);
      doc = reports::FindSJson(fs, pv);
    } else {
      const bounds::CertifyResult res = bounds::Certify(*h.problem, co);
      pv.wall_seconds = Since(t0);
      doc = reports::CertificationJson(res, pv);
    }
  }
  return Dump(doc);
}

/// `eval --x`: the point document (reports/eval_json.h).
std::string EvalPointJson(const ProblemHandle& h,
                          const py::array_t<double, py::array::c_style | py::array::forcecast>& x) {
  const bounds::Vec v = ToVec(x, h.problem->n(), "eval: x");
  py::gil_scoped_release release;
  return Dump(reports::PointEvaluationJson(*h.problem, reports::EvaluatePoint(*h.problem, v)));
}

/// `eval --box`: the enclosure document; `box` is a sequence of (lo, hi) (see ToInterval).
std::string EvalBoxJson(const ProblemHandle& h, const py::sequence& box) {
  const int n = h.problem->n();
  if (static_cast<int>(py::len(box)) != n)
    throw bounds::UsageError("eval: box: problem '" + h.problem->name() + "' has state dimension " +
                             std::to_string(n) + ", got " + std::to_string(py::len(box)) + " intervals");
  bounds::IVec b(n);
  for (int i = 0; i < n; ++i) {
    const std::string what = "eval: box component " + std::to_string(i + 1);
    const py::sequence ends = py::reinterpret_borrow<py::sequence>(box[i]);
    if (py::len(ends) != 2) throw bounds::UsageError(what + ": expected (lo, hi)");
    const bounds::Interval lo = ToInterval(ends[0], what), hi = ToInterval(ends[1], what);
    if (!(lo.lower() <= hi.upper()) || lo.upper() > hi.upper())
      throw bounds::UsageError(what + ": lower end above upper end");
    b[i] = bounds::Interval(lo.lower(), hi.upper());
  }
  py::gil_scoped_release release;
  return Dump(reports::BoxEvaluationJson(*h.problem, b, h.problem->EncloseL(b)));
}

verify::SolverPath ParseSolver(const std::string& solver) {
  if (solver == "structured") return verify::SolverPath::kStructured;
  if (solver == "ipopt") return verify::SolverPath::kGeneral;
  throw bounds::UsageError("solver must be structured or ipopt, not '" + solver + "'");
}

/// `verify` (cli/verify_command.cc): returns (document, exit code, notes).
py::tuple VerifyJson(const ProblemHandle& h, const std::string& method, int samples, double delta, double r,
                     double alpha, double ebar, double qbar, double chi, double S, double s,
                     std::uint64_t seed, const std::string& solver, const std::string& constants,
                     double budget_seconds, const std::string& command_line) {
  const auto t_start = Clock::now();
  const bounds::Problem& problem = *h.problem;
  const bounds::ProblemDefaults d = problem.defaults();
  verify::LemmaCheckOptions lo;
  lo.method = verify::ParseMethod(method);
  lo.controller.delta = delta > 0 ? delta : d.delta;
  lo.controller.r = r > 0 ? r : d.r;
  lo.controller.alpha = alpha > 0 ? alpha : d.alpha;
  lo.controller.path = ParseSolver(solver);
  if (samples < 3) throw bounds::UsageError("samples must be at least 3");
  if (ebar < 0 || qbar < 0) throw bounds::UsageError("ebar and qbar must be >= 0");
  lo.ebar = ebar, lo.qbar = qbar, lo.samples = samples, lo.seed = seed, lo.chi = chi;
  verify::ConstantsRequest cr;
  cr.mode = constants;
  cr.method = lo.method;
  if (S > 0) cr.S = S;
  if (s > 0) cr.s = s;
  cr.ebar = ebar, cr.qbar = qbar;
  cr.controller = lo.controller;
  cr.seed = seed;
  cr.budget_seconds = budget_seconds;
  nlohmann::json doc;
  std::vector<std::string> notes;
  int exit_code = 0;
  {
    py::gil_scoped_release release;
    bounds::Progress progress(InterruptibleProgress());
    cr.progress = &progress;
    const auto t_constants = Clock::now();
    const verify::ChosenConstants chosen = verify::ChooseLemmaConstants(problem, cr);
    notes = chosen.notes;
    const double constants_seconds = Since(t_constants);
    lo.poll = PollInterrupt;
    const verify::LemmaCheckReport report = verify::RunLemmaChecks(problem, chosen.constants, lo);
    reports::Provenance pv;
    pv.command_line = command_line;
    pv.seeds["samples"] = seed;
    if (!chosen.constants.certified) pv.seeds["sampled_constants"] = seed;
    pv.budgets["constants_budget_seconds"] = budget_seconds;
    pv.budgets["samples"] = samples;
    pv.phases.emplace_back("constants (" + constants + ")", constants_seconds);
    pv.phases.emplace_back("lemma checks", report.seconds);
    pv.wall_seconds = Since(t_start);
    doc = reports::VerifyToJson(problem.name(), lo, report, pv);
    exit_code = reports::VerifyExitCode(report);
  }
  return py::make_tuple(Dump(doc), exit_code, notes);
}

/// `simulate` (cli/simulate_command.cc): returns (document, trajectories), the trajectories as
/// arrays of shape (steps + 1, n), x(k delta) per run.
py::tuple SimulateJson(const ProblemHandle& h, const std::string& method, double delta, double ebar, double qbar,
                       double T, int runs, std::uint64_t seed, double S, double r, double alpha,
                       const std::string& solver, const std::string& noise, const std::string& integrator,
                       int threads, const py::object& initial_states, const std::string& command_line) {
  const bounds::Problem& problem = *h.problem;
  verify::SimulationOptions so;
  so.method = verify::ParseMethod(method);
  so.controller.delta = delta;
  so.controller.r = r;
  so.controller.alpha = alpha;
  so.controller.path = ParseSolver(solver);
  if (noise != "ball" && noise != "sphere")
    throw bounds::UsageError("noise must be ball or sphere, not '" + noise + "'");
  so.noise_on_sphere = noise == "sphere";
  if (integrator == "auto") so.integrator = verify::Integrator::kAuto;
  else if (integrator == "exact") so.integrator = verify::Integrator::kExact;
  else if (integrator == "odeint") so.integrator = verify::Integrator::kOdeint;
  else throw bounds::UsageError("integrator must be auto, exact or odeint");
  so.ebar = ebar, so.qbar = qbar, so.T = T, so.runs = runs, so.seed = seed;
  so.S = S > 0 ? S : problem.defaults().S;
  so.threads = threads;
  if (!initial_states.is_none()) {
    const auto a = py::cast<py::array_t<double, py::array::c_style | py::array::forcecast>>(initial_states);
    if (a.ndim() != 2 || a.shape(1) != problem.n())
      throw bounds::UsageError("initial_states: expected an array of shape (runs, " + std::to_string(problem.n()) + ")");
    for (py::ssize_t i = 0; i < a.shape(0); ++i) {
      bounds::Vec x(problem.n());
      for (int j = 0; j < problem.n(); ++j) x[j] = a.at(i, j);
      so.initial_states.push_back(x);
    }
    so.runs = static_cast<int>(so.initial_states.size());
  }
  verify::SimulationResult result;
  double seconds = 0;
  {
    py::gil_scoped_release release;
    const auto t0 = Clock::now();
    so.poll = PollInterrupt;
    result = verify::Simulate(problem, so);
    seconds = Since(t0);
  }
  reports::Provenance pv;
  pv.command_line = command_line;
  pv.phases.emplace_back("simulate", seconds);
  pv.wall_seconds = seconds;
  const nlohmann::json doc = reports::SimulateToJson(problem.name(), so, result, pv);
  py::list trajectories;
  for (const verify::RunResult& run : result.runs) {
    py::array_t<double> a({static_cast<py::ssize_t>(run.samples.size()), static_cast<py::ssize_t>(problem.n())});
    for (std::size_t k = 0; k < run.samples.size(); ++k)
      for (int j = 0; j < problem.n(); ++j) a.mutable_at(k, j) = run.samples[k][j];
    trajectories.append(a);
  }
  return py::make_tuple(Dump(doc), trajectories);
}

/// --report: the HTML report and its Markdown summary from a result document. A certify document
/// gets the decay samples of its problem for the plot (reports/report.h AddDecaySamples).
void WriteReport(const std::string& doc_text, const std::string& html_path, const ProblemHandle* h) {
  nlohmann::json doc = nlohmann::json::parse(doc_text);
  py::gil_scoped_release release;
  if (h != nullptr && doc.value("command", "") == "certify") reports::AddDecaySamples(doc, *h->problem);
  reports::WriteReportFiles(doc, html_path);
}

/// Raises the bounds_check exception of a C++ exception (docs/python.md "Errors").
void TranslateExceptions(std::exception_ptr p) {
  const auto raise = [](const char* cls_name, py::tuple args) {
    py::object cls = py::module_::import("bounds_check.errors").attr(cls_name);
    py::object exc = cls(*args);
    PyErr_SetObject(cls.ptr(), exc.ptr());
  };
  try {
    if (p) std::rethrow_exception(p);
  } catch (const bounds::Cancelled&) {
    // PyErr_CheckSignals left the KeyboardInterrupt (or the handler's exception) pending.
    if (!PyErr_Occurred()) PyErr_SetNone(PyExc_KeyboardInterrupt);
  } catch (const bounds::InputError& e) {
    raise("InputError", py::make_tuple(e.what(), e.file(), e.line(), e.col()));
  } catch (const bounds::UsageError& e) {
    raise("UsageError", py::make_tuple(e.what()));
  } catch (const std::invalid_argument& e) {
    raise("UsageError", py::make_tuple(e.what()));
  } catch (const py::error_already_set&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const std::exception& e) {
    raise("InternalError", py::make_tuple(e.what()));
  }
}

}  // namespace

}  // namespace fbv::python

PYBIND11_MODULE(_core, m) {
  using namespace fbv;
  using namespace fbv::python;
  m.doc() = "bounds_check._core: the C++ layer of the bounds_check package (use bounds_check)";
  py::register_exception_translator(&TranslateExceptions);

  py::class_<ProblemHandle>(m, "ProblemHandle")
      .def_property_readonly("name", [](const ProblemHandle& h) { return h.problem->name(); })
      .def_property_readonly("description", [](const ProblemHandle& h) { return h.problem->description(); })
      .def_property_readonly("n", [](const ProblemHandle& h) { return h.problem->n(); })
      .def_property_readonly("m", [](const ProblemHandle& h) { return h.problem->m(); })
      .def_property_readonly("control_affine", [](const ProblemHandle& h) { return h.problem->control_affine(); })
      .def_property_readonly("capabilities", [](const ProblemHandle& h) { return Capabilities(*h.problem); })
      .def("exact_flow",
           [](const ProblemHandle& h, const py::array_t<double, py::array::c_style | py::array::forcecast>& x,
              const py::array_t<double, py::array::c_style | py::array::forcecast>& u,
              const py::array_t<double, py::array::c_style | py::array::forcecast>& q, double t) {
             const auto* flow = bounds::FindCapability<bounds::ExactFlow>(*h.problem);
             if (flow == nullptr)
               throw bounds::UsageError("exact_flow: problem '" + h.problem->name() +
                                        "' has no closed-form sample-and-hold flow (only the built-in endi has one)");
             const int n = h.problem->n();
             return ToArray(flow->Flow(ToVec(x, n, "exact_flow: x"), ToVec(u, h.problem->m(), "exact_flow: u"),
                                       ToVec(q, n, "exact_flow: q"), t));
           })
      .def_property_readonly("input_box",
                             [](const ProblemHandle& h) {
                               std::vector<std::pair<double, double>> U;
                               for (const bounds::Interval& u : h.problem->input_box()) U.emplace_back(u.lower(), u.upper());
                               return U;
                             })
      .def_property_readonly("defaults",
                             [](const ProblemHandle& h) {
                               const bounds::ProblemDefaults d = h.problem->defaults();
                               py::dict out;
                               out["S"] = d.S, out["s"] = d.s, out["delta"] = d.delta, out["r"] = d.r, out["alpha"] = d.alpha;
                               return out;
                             })
      .def("L",
           [](const ProblemHandle& h, const py::array_t<double, py::array::c_style | py::array::forcecast>& x) {
             return h.problem->L(ToVec(x, h.problem->n(), "L: x"));
           })
      .def("f",
           [](const ProblemHandle& h, const py::array_t<double, py::array::c_style | py::array::forcecast>& x,
              const py::array_t<double, py::array::c_style | py::array::forcecast>& u) {
             return ToArray(h.problem->F(ToVec(x, h.problem->n(), "f: x"), ToVec(u, h.problem->m(), "f: u")));
           });

  m.def("builtin_problem_names", &clf::BuiltinProblemNames);
  m.def("load", &Load, py::arg("name_or_path"));
  m.def("load_text", &LoadText, py::arg("text"), py::arg("path"));
  m.def("certify", &CertifyJson, py::arg("problem"), py::arg("method"), py::arg("S"), py::arg("s"), py::arg("ehat"),
        py::arg("qhat"), py::arg("delta"), py::arg("r"), py::arg("alpha"), py::arg("margin"), py::arg("tol"),
        py::arg("budget_seconds"), py::arg("parallel"), py::arg("find_S"), py::arg("find_S_budget_seconds"),
        py::arg("command_line"), py::arg("construction") = "paper");
  m.def("eval_point", &EvalPointJson, py::arg("problem"), py::arg("x"));
  m.def("eval_box", &EvalBoxJson, py::arg("problem"), py::arg("box"));
  m.def("verify", &VerifyJson, py::arg("problem"), py::arg("method"), py::arg("samples"), py::arg("delta"),
        py::arg("r"), py::arg("alpha"), py::arg("ebar"), py::arg("qbar"), py::arg("chi"), py::arg("S"), py::arg("s"),
        py::arg("seed"), py::arg("solver"), py::arg("constants"), py::arg("budget_seconds"), py::arg("command_line"));
  m.def("simulate", &SimulateJson, py::arg("problem"), py::arg("method"), py::arg("delta"), py::arg("ebar"),
        py::arg("qbar"), py::arg("T"), py::arg("runs"), py::arg("seed"), py::arg("S"), py::arg("r"), py::arg("alpha"),
        py::arg("solver"), py::arg("noise"), py::arg("integrator"), py::arg("threads"), py::arg("initial_states"),
        py::arg("command_line"));
  m.def("write_report", &WriteReport, py::arg("document"), py::arg("html_path"), py::arg("problem") = nullptr);
  m.def("rounding_self_test", &bounds::RoundingSelfTest);
  m.def("version", [] { return std::string(bounds::Version()) + " (commit " + bounds::GitCommit() + ")"; });
}

#include "verify/empirical_limit.h"

#include <chrono>
#include <cmath>

#include "bounds/errors.h"

namespace fbv::verify {

std::string LimitParameterName(LimitParameter parameter) {
  return parameter == LimitParameter::kDelta ? "delta" : "ebar";
}

LimitParameter ParseLimitParameter(const std::string& name) {
  if (name == "delta") return LimitParameter::kDelta;
  if (name == "ebar") return LimitParameter::kEbar;
  throw bounds::UsageError("--find-limit must be delta or ebar, not '" + name + "'");
}

namespace {

SimulationOptions AtValue(const EmpiricalLimitOptions& options, double value) {
  SimulationOptions so = options.simulation;
  so.divergence_L = options.divergence_L;
  so.progress = nullptr;
  if (options.parameter == LimitParameter::kDelta) so.controller.delta = value;
  else so.ebar = value;
  return so;
}

double TargetRadius(const bounds::Problem& problem, const EmpiricalLimitOptions& options) {
  return options.s > 0 ? options.s : problem.defaults().s;
}

}  // namespace

LimitEvaluation EvaluateLimitPoint(const bounds::Problem& problem, const EmpiricalLimitOptions& options,
                                   double value) {
  const SimulationResult r = Simulate(problem, AtValue(options, value));
  const TargetReach t = CountTargetReach(r, TargetRadius(problem, options), options.settle_fraction);
  return {value, t.reached, t.runs, t.diverged, t.max_final_norm, t.first_failing_run};
}

EmpiricalLimit FindEmpiricalLimit(const bounds::Problem& problem, const EmpiricalLimitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const bool by_delta = options.parameter == LimitParameter::kDelta;
  const SimulationOptions& so = options.simulation;
  const double s = TargetRadius(problem, options);
  if (!(std::isfinite(s) && s > 0)) throw bounds::UsageError("--s must be a finite number > 0");
  if (!(options.scan_factor > 1) || !std::isfinite(options.scan_factor))
    throw bounds::UsageError("the scan factor of the limit search must be > 1");
  if (!(options.rel_tol > 0)) throw bounds::UsageError("--limit-tol must be > 0");
  if (!(options.settle_fraction > 0 && options.settle_fraction <= 1))
    throw bounds::UsageError("the settle fraction must lie in (0, 1]");
  const double lo = options.lo > 0 ? options.lo : (by_delta ? so.T / 1000 : s / 100);
  const double hi = options.hi > 0 ? options.hi : (by_delta ? so.T / 4 : s);
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi))
    throw bounds::UsageError("the limit search needs 0 < --limit-lo < --limit-hi");
  if (by_delta) CheckSimulationHorizon(so.T, hi);

  EmpiricalLimit out;
  out.parameter = options.parameter;
  out.fixed_delta = so.controller.delta;
  out.fixed_ebar = so.ebar;
  out.qbar = so.qbar;
  out.S = so.S > 0 ? so.S : problem.defaults().S;
  out.s = s;
  out.T = so.T;
  out.runs = so.initial_states.empty() ? so.runs : static_cast<int>(so.initial_states.size());
  out.seed = so.seed;
  out.noise = NoiseModelName(so);
  out.method = MethodName(so.method);
  const auto evaluate = [&](double v) {
    out.evaluations.push_back(EvaluateLimitPoint(problem, options, v));
    const LimitEvaluation& e = out.evaluations.back();
    return e.reached == e.runs;
  };

  double pass = 0, fail = std::numeric_limits<double>::infinity();
  bool have_pass = false;
  if (!by_delta) {
    if (!evaluate(0.0)) {
      out.lo_fails = true;
      out.failing = 0;
      out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return out;
    }
    have_pass = true;
  }
  for (double v = lo;; v = std::min(hi, v * options.scan_factor)) {
    if (evaluate(v)) {
      pass = v, have_pass = true;
    } else {
      fail = v;
      break;
    }
    if (v >= hi) break;
  }
  if (!have_pass) {
    out.lo_fails = true;
    out.failing = fail;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }
  if (std::isfinite(fail)) {
    const double tol = options.rel_tol * std::max(pass, lo);
    for (int i = 0; i < 60 && fail - pass > tol; ++i) {
      const double mid = (pass + fail) / 2;
      (evaluate(mid) ? pass : fail) = mid;
    }
  }
  out.limit = pass;
  out.failing = fail;
  out.bracketed = std::isfinite(fail);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

void AddToSummary(const EmpiricalLimit& limit, EmpiricalSummary* summary) {
  if (limit.parameter == LimitParameter::kDelta) {
    summary->delta_limit = limit.limit;
    summary->delta_is_lower_bound = !limit.bracketed && !limit.lo_fails;
  } else {
    summary->ebar_limit = limit.limit;
    summary->ebar_is_lower_bound = !limit.bracketed && !limit.lo_fails;
  }
  summary->runs = limit.runs;
  summary->seed = limit.seed;
  summary->noise = limit.noise;
}

double ConservatismRatio(double certified, double empirical) {
  if (!(std::isfinite(certified) && certified > 0 && std::isfinite(empirical) && empirical > 0))
    return std::numeric_limits<double>::quiet_NaN();
  return certified / empirical;
}

}  // namespace fbv::verify

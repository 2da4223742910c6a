#include "verify/simulate.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <thread>

#include "bounds/errors.h"
#include "verify/endi_obc.h"

namespace fbv::verify {

namespace {

std::uint64_t SplitMix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

bool UseExact(const bounds::Problem& problem, Integrator integrator) {
  if (integrator == Integrator::kExact && !problem.has_exact_flow())
    throw bounds::UsageError("problem '" + problem.name() + "' has no exact sample-and-hold flow");
  return integrator == Integrator::kExact ||
         (integrator == Integrator::kAuto && problem.has_exact_flow());
}

RunResult SimulateOne(const bounds::Problem& problem, const SimulationOptions& opt, int run,
                      const Vec& x0, bool exact) {
  const auto start = std::chrono::steady_clock::now();
  const int n = problem.n();
  const double delta = opt.controller.delta;
  const int steps = static_cast<int>(std::llround(opt.T / delta));
  auto controller = opt.make_controller ? opt.make_controller() : MakeController(problem, opt.method, opt.controller);
  RunResult result;
  result.samples.reserve(steps + 1);
  Vec x = x0;
  result.samples.push_back(x);
  result.L.push_back(problem.L(x));
  result.max_norm = x.norm();
  const Integrator flow = exact ? Integrator::kExact : Integrator::kOdeint;
  for (int k = 0; k < steps; ++k) {
    Vec e, q;
    ControlStep step;
    if (opt.worst_case_noise) {
      step = WorstCaseNoise(problem, *controller, x, opt.ebar, opt.qbar, delta, flow, opt.seed, run,
                            k, &e, &q);
    } else {
      e = opt.ebar * NoiseSample(n, opt.seed, run, k, 0, opt.noise_on_sphere);
      q = opt.qbar * NoiseSample(n, opt.seed, run, k, 1, opt.noise_on_sphere);
      step = controller->Compute(x + e);
    }
    x = FlowOneStep(problem, x, step.u, q, delta, flow);
    result.samples.push_back(x);
    result.max_norm = std::max(result.max_norm, x.norm());
    if (!x.allFinite() || x.norm() > 1e6) {
      result.diverged = true;
      break;
    }
    result.L.push_back(problem.L(x));
    if (!(result.L.back() <= opt.divergence_L)) {
      result.diverged = true;
      break;
    }
    if (result.first_L_increase < 0 && result.L[k + 1] > result.L[k] * (1 + 1e-9) + 1e-12)
      result.first_L_increase = k;
  }
  result.final_norm = x.norm();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

std::string NoiseModelName(const SimulationOptions& options) {
  if (options.worst_case_noise) return "worst-case";
  return options.noise_on_sphere ? "sphere" : "ball";
}

ControlStep WorstCaseNoise(const bounds::Problem& problem, Controller& controller, const Vec& x,
                           double ebar, double qbar, double delta, Integrator integrator,
                           std::uint64_t seed, int run, int step, Vec* e, Vec* q) {
  const int n = problem.n();
  Vec g;
  EvalLWithGradient(problem, x, &g);
  const double gn = g.norm();
  const bool has_up = gn > 0 && std::isfinite(gn);
  // Unit directions: +-grad L / |grad L| first (so that ties keep q along +grad L), the unit vectors,
  // and the seeded sphere samples of this step.
  const auto directions = [&](int kind) {
    std::vector<Vec> d;
    if (has_up) d.push_back(g / gn), d.push_back(-g / gn);
    for (int i = 0; i < n; ++i) d.push_back(Vec::Unit(n, i)), d.push_back(-Vec::Unit(n, i));
    const Vec r = NoiseSample(n, seed, run, step, kind, true);
    d.push_back(r), d.push_back(-r);
    return d;
  };
  const std::vector<Vec> e_dirs = ebar > 0 ? directions(0) : std::vector<Vec>{Vec::Zero(n)};
  const std::vector<Vec> q_dirs = qbar > 0 ? directions(1) : std::vector<Vec>{Vec::Zero(n)};
  ControlStep best;
  double worst = -std::numeric_limits<double>::infinity();
  for (const Vec& de : e_dirs) {
    ControlStep s = controller.Compute(x + ebar * de);
    bool improved = false;
    for (const Vec& dq : q_dirs) {
      const Vec next = FlowOneStep(problem, x, s.u, qbar * dq, delta, integrator);
      double l = problem.L(next);
      if (!std::isfinite(l)) l = std::numeric_limits<double>::infinity();
      if (l > worst || best.u.size() == 0) worst = l, *e = ebar * de, *q = qbar * dq, improved = true;
    }
    if (improved) best = std::move(s);
  }
  return best;
}

TargetReach CountTargetReach(const SimulationResult& result, double s, double settle_fraction) {
  TargetReach t;
  t.runs = static_cast<int>(result.runs.size());
  const int steps = static_cast<int>(result.times.size()) - 1;
  const int first = std::clamp(
      static_cast<int>(std::ceil((1.0 - settle_fraction) * std::max(0, steps) - 1e-9)), 0,
      std::max(0, steps));
  for (int i = 0; i < t.runs; ++i) {
    const RunResult& r = result.runs[i];
    t.max_final_norm = std::max(t.max_final_norm, r.final_norm);
    bool in = !r.diverged && !r.samples.empty();
    if (r.diverged) ++t.diverged;
    for (int k = first; in && k <= steps; ++k) {
      const Vec& x = r.samples[std::min<std::size_t>(k, r.samples.size() - 1)];
      if (!(x.norm() <= s)) in = false;
    }
    if (in) ++t.reached;
    else if (t.first_failing_run < 0) t.first_failing_run = i;
  }
  return t;
}

std::string MetricMeanName(MetricMean mean) {
  return mean == MetricMean::kNormOfMean ? "norm-of-mean" : "mean-of-norms";
}

std::string MetricTimeName(MetricTime time) {
  return time == MetricTime::kFinal ? "final" : "time-average";
}

MetricMean ParseMetricMean(const std::string& name) {
  if (name == "norm-of-mean") return MetricMean::kNormOfMean;
  if (name == "mean-of-norms") return MetricMean::kMeanOfNorms;
  throw bounds::UsageError("--metric-mean must be norm-of-mean or mean-of-norms, not '" + name + "'");
}

MetricTime ParseMetricTime(const std::string& name) {
  if (name == "final") return MetricTime::kFinal;
  if (name == "time-average") return MetricTime::kTimeAverage;
  throw bounds::UsageError("--metric-time must be final or time-average, not '" + name + "'");
}

MetricValue EvaluateMetric(const std::vector<double>& norm_of_mean, const std::vector<double>& std_norm,
                           const std::vector<double>& mean_of_norms,
                           const std::vector<double>& std_of_norms, const MetricDefinition& metric,
                           double T, double delta) {
  const bool of_mean = metric.mean == MetricMean::kNormOfMean;
  const std::vector<double>& m = of_mean ? norm_of_mean : mean_of_norms;
  const std::vector<double>& d = of_mean ? std_norm : std_of_norms;
  const long steps = std::llround(T / delta);
  if (steps < 0 || static_cast<size_t>(steps) >= m.size() || static_cast<size_t>(steps) >= d.size())
    throw bounds::UsageError("metric horizon T = " + std::to_string(T) +
                             " exceeds the simulated curves");
  if (metric.time == MetricTime::kFinal) return {m[steps], d[steps]};
  MetricValue v;
  for (long k = 0; k <= steps; ++k) v.M += m[k], v.D += d[k];
  v.M /= static_cast<double>(steps + 1);
  v.D /= static_cast<double>(steps + 1);
  return v;
}

std::optional<Vec> PaperInitialState(const bounds::Problem& problem) {
  if (!IsEndiProblem(problem)) return std::nullopt;
  Vec x(5);
  x << -1.0, 0.5, 0.2, 0.1, 0.1;
  return x;
}

Vec ParseState(const std::string& text, int n, const std::string& option) {
  std::string spaced = text;
  for (char& c : spaced)
    if (c == ',') c = ' ';
  std::istringstream in(spaced);
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(v))
      throw bounds::UsageError(option + ": '" + token + "' is not a finite number");
    values.push_back(v);
  }
  if (static_cast<int>(values.size()) != n)
    throw bounds::UsageError(option + ": expected " + std::to_string(n) + " components, got " +
                             std::to_string(values.size()));
  return Eigen::Map<const Vec>(values.data(), n);
}

std::vector<Vec> InitialStates(int n, double S, int count, std::uint64_t seed) {
  std::mt19937_64 rng(SplitMix(seed ^ 0x1a2b3c4dULL));
  std::normal_distribution<double> normal;
  std::vector<Vec> states;
  for (int i = 0; i < count; ++i) {
    Vec g(n);
    if (i == 0 && n == 5) {
      g << -1.0, 0.5, 0.2, 0.1, 0.1;  // the paper's initial state (docs/theory.md 6.3)
    } else {
      do {
        for (int j = 0; j < n; ++j) g[j] = normal(rng);
      } while (g.norm() == 0);
    }
    states.push_back(S * g / g.norm());
  }
  return states;
}

Vec NoiseSample(int n, std::uint64_t seed, int run, int step, int kind, bool on_sphere) {
  std::uint64_t key = SplitMix(seed);
  key = SplitMix(key ^ static_cast<std::uint64_t>(run));
  key = SplitMix(key ^ (static_cast<std::uint64_t>(step) << 1 | static_cast<std::uint64_t>(kind)));
  std::mt19937_64 rng(key);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Vec g(n);
  do {
    for (int j = 0; j < n; ++j) g[j] = normal(rng);
  } while (g.norm() == 0);
  const double radius = on_sphere ? 1.0 : std::pow(uniform(rng), 1.0 / n);
  return radius * g / g.norm();
}

Vec FlowOneStep(const bounds::Problem& problem, const Vec& x, const Vec& u, const Vec& q,
                double delta, Integrator integrator) {
  if (UseExact(problem, integrator)) return problem.ExactFlow(x, u, q, delta);
  using State = std::vector<double>;
  namespace odeint = boost::numeric::odeint;
  const int n = static_cast<int>(x.size());
  State s(x.data(), x.data() + n);
  const auto rhs = [&](const State& y, State& dy, double) {
    const Vec f = problem.F(Eigen::Map<const Vec>(y.data(), n), u) + q;
    dy.assign(f.data(), f.data() + n);
  };
  odeint::integrate_adaptive(
      odeint::make_controlled(kOdeintTolerance, kOdeintTolerance, odeint::runge_kutta_dopri5<State>()),
      rhs, s, 0.0, delta, delta / 10);
  return Eigen::Map<const Vec>(s.data(), n);
}

void CheckSimulationHorizon(double T, double delta) {
  if (!(std::isfinite(delta) && delta > 0)) throw bounds::UsageError("--delta must be a finite number > 0");
  if (!(std::isfinite(T) && T > 0)) throw bounds::UsageError("--T must be a finite number > 0");
  const double steps = std::round(T / delta);
  const auto text = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  if (!(steps >= 1))
    throw bounds::UsageError("--T " + text(T) + " is shorter than half the sampling period delta = " + text(delta) +
                             ": no sampling step");
  if (!(steps <= kMaxSimulationSteps))
    throw bounds::UsageError("--T " + text(T) + " with delta = " + text(delta) + " takes " + text(steps) +
                             " sampling steps, more than the limit " + text(kMaxSimulationSteps));
}

SimulationResult Simulate(const bounds::Problem& problem, const SimulationOptions& options) {
  SimulationOptions opt = options;
  CheckSimulationHorizon(opt.T, opt.controller.delta);
  if (!(std::isfinite(opt.ebar) && opt.ebar >= 0)) throw bounds::UsageError("--ebar must be a finite number >= 0");
  if (!(std::isfinite(opt.qbar) && opt.qbar >= 0)) throw bounds::UsageError("--qbar must be a finite number >= 0");
  if (opt.runs < 1) throw bounds::UsageError("--runs must be at least 1");
  if (!(opt.divergence_L > 0)) throw bounds::UsageError("the divergence bound on L must be > 0");
  if (!std::isfinite(opt.S)) throw bounds::UsageError("--S must be a finite number");
  if (!(opt.S > 0)) opt.S = problem.defaults().S;
  const bool exact = UseExact(problem, opt.integrator);
  std::vector<Vec> x0 = opt.initial_states.empty()
                            ? InitialStates(problem.n(), opt.S, opt.runs, opt.seed)
                            : opt.initial_states;
  if (static_cast<int>(x0.size()) != opt.runs) opt.runs = static_cast<int>(x0.size());
  for (const Vec& x : x0)
    if (x.size() != problem.n())
      throw bounds::UsageError("initial state of dimension " + std::to_string(x.size()) +
                               " for problem '" + problem.name() + "' of dimension " +
                               std::to_string(problem.n()));

  SimulationResult result;
  result.integrator = exact ? "exact" : "odeint-dopri5";
  result.runs.resize(opt.runs);
  const int threads = opt.controller.path == SolverPath::kGeneral
                          ? 1
                          : std::max(1, std::min(opt.threads, opt.runs));
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  const auto worker = [&](bool caller) {
    for (int i = next++; i < opt.runs && !stop.load(); i = next++) {
      result.runs[i] = SimulateOne(problem, opt, i, x0[i], exact);
      if (opt.progress) opt.progress->Advance();
      if (caller && opt.poll) opt.poll();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, false);
  try {
    worker(true);
  } catch (...) {
    stop = true;
    for (auto& t : pool) t.join();
    throw;
  }
  for (auto& t : pool) t.join();

  const int steps = static_cast<int>(std::llround(opt.T / opt.controller.delta));
  const int n = problem.n();
  double total_seconds = 0;
  for (const RunResult& r : result.runs) total_seconds += r.seconds;
  result.seconds_per_run = total_seconds / opt.runs;
  for (int k = 0; k <= steps; ++k) {
    Vec mean = Vec::Zero(n), sq = Vec::Zero(n);
    double norm_sum = 0, norm_sq = 0;
    for (const RunResult& r : result.runs) {
      const Vec& x = r.samples[std::min<size_t>(k, r.samples.size() - 1)];
      mean += x;
      norm_sum += x.norm();
    }
    mean /= opt.runs;
    const double mean_norm = norm_sum / opt.runs;
    for (const RunResult& r : result.runs) {
      const Vec& x = r.samples[std::min<size_t>(k, r.samples.size() - 1)];
      sq += (x - mean).cwiseAbs2();
      norm_sq += (x.norm() - mean_norm) * (x.norm() - mean_norm);
    }
    const Vec std_dev = opt.runs > 1 ? Vec((sq / (opt.runs - 1)).cwiseSqrt()) : Vec::Zero(n);
    result.times.push_back(k * opt.controller.delta);
    result.mean_norm.push_back(mean.norm());
    result.std_norm.push_back(std_dev.norm());
    result.mean_of_norms.push_back(mean_norm);
    result.std_of_norms.push_back(opt.runs > 1 ? std::sqrt(norm_sq / (opt.runs - 1)) : 0.0);
  }
  const MetricValue mv = EvaluateMetric(result.mean_norm, result.std_norm, result.mean_of_norms,
                                        result.std_of_norms, opt.metric, steps * opt.controller.delta,
                                        opt.controller.delta);
  result.M = mv.M;
  result.D = mv.D;
  return result;
}

}  // namespace fbv::verify

#include "verify/simulate.h"

#include <atomic>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <thread>

#include "bounds/errors.h"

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
  auto controller = MakeController(problem, opt.method, opt.controller);
  RunResult result;
  result.samples.reserve(steps + 1);
  Vec x = x0;
  result.samples.push_back(x);
  result.max_norm = x.norm();
  for (int k = 0; k < steps; ++k) {
    const Vec e = opt.ebar * NoiseSample(n, opt.seed, run, k, 0, opt.noise_on_sphere);
    const Vec q = opt.qbar * NoiseSample(n, opt.seed, run, k, 1, opt.noise_on_sphere);
    const ControlStep step = controller->Compute(x + e);
    x = FlowOneStep(problem, x, step.u, q, delta, exact ? Integrator::kExact : Integrator::kOdeint);
    result.samples.push_back(x);
    result.max_norm = std::max(result.max_norm, x.norm());
    if (!x.allFinite() || x.norm() > 1e6) {
      result.diverged = true;
      break;
    }
  }
  result.final_norm = x.norm();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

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
  const auto worker = [&] {
    for (int i = next++; i < opt.runs; i = next++) {
      result.runs[i] = SimulateOne(problem, opt, i, x0[i], exact);
      if (opt.progress) opt.progress->Advance();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  const int steps = static_cast<int>(std::llround(opt.T / opt.controller.delta));
  const int n = problem.n();
  double total_seconds = 0;
  for (const RunResult& r : result.runs) total_seconds += r.seconds;
  result.seconds_per_run = total_seconds / opt.runs;
  for (int k = 0; k <= steps; ++k) {
    Vec mean = Vec::Zero(n), sq = Vec::Zero(n);
    for (const RunResult& r : result.runs) {
      const Vec& x = r.samples[std::min<size_t>(k, r.samples.size() - 1)];
      mean += x;
    }
    mean /= opt.runs;
    for (const RunResult& r : result.runs) {
      const Vec& x = r.samples[std::min<size_t>(k, r.samples.size() - 1)];
      sq += (x - mean).cwiseAbs2();
    }
    const Vec std_dev = opt.runs > 1 ? Vec((sq / (opt.runs - 1)).cwiseSqrt()) : Vec::Zero(n);
    result.times.push_back(k * opt.controller.delta);
    result.mean_norm.push_back(mean.norm());
    result.std_norm.push_back(std_dev.norm());
  }
  result.M = result.mean_norm.back();
  result.D = result.std_norm.back();
  return result;
}

}  // namespace fbv::verify

#pragma once
/// @file
/// Sample-and-hold simulation under measurement error and disturbance (docs/theory.md 1 and 6.3):
///   x' = f(x, u_k) + q_k on [k delta, (k+1) delta),  u_k = kappa(x_k + e_k),
/// with e_k, q_k drawn i.i.d. uniformly in the balls of radius ebar and qbar (or on the spheres),
/// from a seeded stream that depends only on (seed, run, step): every method sees the same noise.
/// Between samples the flow is exact where the problem has one (ENDI, docs/theory.md 6.4), else
/// Boost.Odeint's Dormand-Prince 5(4) restarted at every sampling instant (tolerance 1e-10).
///
/// Metrics (docs/theory.md 6.3 [C]): by default M = ||mean_i x^i(t_f)||, D = ||std_i x^i(t_f)||
/// (component-wise sample standard deviation with N - 1, then the Euclidean norm); the alternatives
/// of docs/reproduction.md (mean and std of the norms ||x^i||; time average over the sampling
/// instants instead of the final time) are computed from the same runs. All four curves are kept.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bounds/problem.h"
#include "bounds/progress.h"
#include "verify/controllers.h"

namespace fbv::verify {

/// Absolute and relative tolerance of the odeint (dopri5) flow between samples.
inline constexpr double kOdeintTolerance = 1e-10;

/// The most sampling steps one run may take (round(T / delta)): each step is stored (x(k delta)
/// for the curves), so a horizon beyond this is refused rather than allowed to exhaust memory.
inline constexpr double kMaxSimulationSteps = 1e7;

/// Throws bounds::UsageError naming the option unless T and delta are finite and > 0 and the
/// run takes between 1 and kMaxSimulationSteps sampling steps (round(T / delta)): T = inf or
/// 1e30 once gave zero steps and reported the initial state as the final one.
void CheckSimulationHorizon(double T, double delta);

/// How the flow between samples is computed.
enum class Integrator { kAuto, kExact, kOdeint };

/// Which statistic over the runs M and D are (docs/reproduction.md).
enum class MetricMean {
  kNormOfMean,   ///< M = ||mean_i x^i||, D = ||std_i x^i|| (component-wise std, then the norm)
  kMeanOfNorms,  ///< M = mean_i ||x^i||, D = std_i ||x^i||
};

/// At which time M and D are read (docs/reproduction.md).
enum class MetricTime {
  kFinal,        ///< at t_f = T
  kTimeAverage,  ///< the mean over the sampling instants 0, delta, ..., T
};

/// The definition of M and D of Tables 3/4 (the paper leaves it unstated).
struct MetricDefinition {
  MetricMean mean = MetricMean::kNormOfMean;
  MetricTime time = MetricTime::kFinal;
};

/// "norm-of-mean" | "mean-of-norms".
std::string MetricMeanName(MetricMean mean);
/// "final" | "time-average".
std::string MetricTimeName(MetricTime time);
/// Parses MetricMeanName's names; throws bounds::UsageError otherwise.
MetricMean ParseMetricMean(const std::string& name);
/// Parses MetricTimeName's names; throws bounds::UsageError otherwise.
MetricTime ParseMetricTime(const std::string& name);

/// One simulation campaign (one method, one delta, one (ebar, qbar)).
struct SimulationOptions {
  Method method = Method::kObc;
  ControllerParams controller;   ///< delta, r, alpha, solver path
  double ebar = 0.0;             ///< measurement-error bound [x]
  double qbar = 0.0;             ///< disturbance bound [x]/[t]
  double T = 20.0;               ///< horizon t_f [t]
  int runs = 20;                 ///< number of initial states
  std::uint64_t seed = 1;        ///< seeds the initial states and the noise
  double S = 0.0;                ///< norm of the initial states; <= 0 means problem.defaults().S
  bool noise_on_sphere = false;  ///< draw e_k, q_k on the spheres (worst magnitude) instead
  /// Worst-case noise (overrides noise_on_sphere; see WorstCaseNoise): e_k and q_k on the spheres,
  /// the candidate pair that maximises L(x_{k+1}).
  bool worst_case_noise = false;
  /// Stop a run as diverged once L(x_k) exceeds this (besides ||x|| > 1e6 or non-finite); the
  /// run then holds its last state for the curves. +inf (the default) never stops on L.
  double divergence_L = std::numeric_limits<double>::infinity();
  Integrator integrator = Integrator::kAuto;
  int threads = 1;               ///< parallel runs (forced to 1 for the Ipopt path)
  std::vector<Vec> initial_states;  ///< when non-empty, used instead of generated ones
  MetricDefinition metric;          ///< what M and D are (default: docs/theory.md 6.3)
  /// Optional progress reporter (not owned): Advance() after each run, from the run's thread.
  /// The caller sets the phase (SetPhase("simulate", runs, "runs")).
  bounds::Progress* progress = nullptr;
  /// Optional: called on the calling thread after each of its runs; it may throw to stop the
  /// simulation (the Python module throws bounds::Cancelled on Ctrl-C). The other workers finish
  /// the run they are in, are joined, and the exception propagates; there is no result.
  std::function<void()> poll;
  /// Optional: the feedback of every run (e.g. a certified input table, verify/table_controller.h)
  /// instead of MakeController(method); called once per run.
  std::function<std::unique_ptr<Controller>()> make_controller;
};

/// One trajectory.
struct RunResult {
  std::vector<Vec> samples;  ///< x(k delta), k = 0 .. steps
  double final_norm = 0.0;
  double max_norm = 0.0;
  std::vector<double> L;     ///< L(x(k delta)) at the samples (the CLF along the run)
  /// First k with L(x((k+1) delta)) > L(x(k delta)) * (1 + 1e-9) + 1e-12, or -1: where the CLF
  /// first fails to decrease over a sampling interval.
  int first_L_increase = -1;
  double seconds = 0.0;      ///< wall time of this run
  bool diverged = false;     ///< left ||x|| <= 1e6, became non-finite or exceeded divergence_L (then stopped)
};

/// The outcome of a campaign.
struct SimulationResult {
  double M = 0.0;
  double D = 0.0;
  double seconds_per_run = 0.0;
  std::vector<double> times;      ///< k delta
  std::vector<double> mean_norm;  ///< ||mean_i x^i(t)|| at each sampling instant
  std::vector<double> std_norm;   ///< ||std_i x^i(t)||
  std::vector<double> mean_of_norms;  ///< mean_i ||x^i(t)||
  std::vector<double> std_of_norms;   ///< std_i ||x^i(t)|| (N - 1)
  std::vector<RunResult> runs;
  std::string integrator;         ///< "exact" or "odeint-dopri5"
};

/// M and D of `metric` read from the curves of `result` over [0, T] (T <= the simulated horizon;
/// the curves are sampled every `delta`). Throws bounds::UsageError when T exceeds the curves.
struct MetricValue {
  double M = 0.0, D = 0.0;
};
MetricValue EvaluateMetric(const std::vector<double>& norm_of_mean, const std::vector<double>& std_norm,
                           const std::vector<double>& mean_of_norms,
                           const std::vector<double>& std_of_norms, const MetricDefinition& metric,
                           double T, double delta);

/// The paper's initial state (-1, 0.5, 0.2, 0.1, 0.1) for ENDI (docs/theory.md 6.3), which
/// defines S; nullopt for other problems.
std::optional<Vec> PaperInitialState(const bounds::Problem& problem);

/// Parses "x1,...,xn" (commas and/or spaces) into a state of dimension n. Throws
/// bounds::UsageError naming the option on a bad number or a wrong dimension.
Vec ParseState(const std::string& text, int n, const std::string& option);

/// The `count` initial states of norm S for a problem of dimension n: x0^i = S g_i / ||g_i|| with
/// g_i ~ N(0, I) from `seed` (docs/theory.md 6.3 [C], the same for every method). For ENDI (n = 5)
/// the paper's state (-1, 0.5, 0.2, 0.1, 0.1), scaled to norm S, is state 0.
std::vector<Vec> InitialStates(int n, double S, int count, std::uint64_t seed);

/// e_k (kind 0) or q_k (kind 1) of run `run` at step `step`: a unit-ball (or unit-sphere) sample
/// that the caller scales by ebar or qbar. Depends only on (seed, run, step, kind).
Vec NoiseSample(int n, std::uint64_t seed, int run, int step, int kind, bool on_sphere);

/// "ball", "sphere" or "worst-case": the noise model of `options`.
std::string NoiseModelName(const SimulationOptions& options);

/// The worst-case noise of one step (docs/reproduction.md, "Empirical limits"): a one-step (greedy)
/// adversary. The measurement error e on the sphere |e| = ebar and the disturbance q on |q| = qbar
/// (held on the interval) are chosen jointly among the candidate directions +-grad L(x)/|grad L(x)|
/// (q along +grad L pushes L up), +- the unit vectors and +- the seeded sphere sample of
/// (seed, run, step): the pair whose input kappa(x + e) (from `controller`, which keeps its warm
/// start from the last candidate) and flow give the largest L(x_{k+1}). No search over whole noise
/// sequences. Writes the chosen noise into e and q and returns the chosen control step.
ControlStep WorstCaseNoise(const bounds::Problem& problem, Controller& controller, const Vec& x,
                           double ebar, double qbar, double delta, Integrator integrator,
                           std::uint64_t seed, int run, int step, Vec* e, Vec* q);

/// How many runs of `result` reached the target ball B_s and stayed: run i counts when
/// ||x^i(k delta)|| <= s at every sample with k delta >= (1 - settle_fraction) T (the final
/// sample always belongs to that tail) and it did not diverge.
struct TargetReach {
  int reached = 0;            ///< runs in B_s over the whole tail
  int runs = 0;
  int diverged = 0;           ///< runs stopped as diverged
  double max_final_norm = 0;  ///< the largest ||x^i(T)|| (of the last state of a stopped run)
  int first_failing_run = -1; ///< the first run that did not reach B_s, or -1
};
TargetReach CountTargetReach(const SimulationResult& result, double s, double settle_fraction = 0.25);

/// Runs the campaign. Throws bounds::UsageError for invalid options.
SimulationResult Simulate(const bounds::Problem& problem, const SimulationOptions& options);

/// x((k+1) delta) from x(k delta) = x under constant u and q (exact flow or odeint).
Vec FlowOneStep(const bounds::Problem& problem, const Vec& x, const Vec& u, const Vec& q,
                double delta, Integrator integrator);

}  // namespace fbv::verify

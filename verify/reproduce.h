#pragma once
/// @file
/// Reproduction of the seed's case study (docs/theory.md 6): 3 methods x delta in {0.5, 0.25} x
/// ebar, qbar in {0, 0.01, 0.1, 1} x 20 initial states, with the seed's Tables 2-4 beside ours and
/// the seed's qualitative claims evaluated on both. Cells run in parallel on the structured
/// (thread-safe) controllers; the same initial states and the same noise for every method.

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "verify/simulate.h"

namespace fbv::verify {

/// Where the runs of a cell start.
enum class InitialKind {
  kRandom,  ///< `runs` seeded states of norm S (docs/theory.md 6.3; state 0 the paper's)
  kFixed,   ///< every run from one state (x0, or the paper's state)
};

/// "random" | "fixed".
std::string InitialKindName(InitialKind kind);
/// Parses InitialKindName's names; throws bounds::UsageError otherwise.
InitialKind ParseInitialKind(const std::string& name);

/// The choices the paper leaves out (docs/reproduction.md): initial states, horizon, metric
/// definition, noise model. A named setup fixes them all.
struct ReproduceSetup {
  std::string name = "documented";
  std::string description;
  InitialKind initial = InitialKind::kRandom;
  Vec x0;             ///< kFixed: the state (empty: the paper's state of the problem)
  double T = 20.0;    ///< horizon t_f
  MetricDefinition metric;
  bool noise_on_sphere = false;
};

/// The setup's canonical name "INITIAL/T<T>/MEAN/TIME/NOISE", e.g.
/// "random/T20/norm-of-mean/final/ball" (the documented default); x0 is not part of it.
std::string CanonicalSetupName(const ReproduceSetup& setup);

/// The named setups of docs/reproduction.md: "documented" (docs/theory.md 6.3, the default),
/// "paper-state" (the documented one, all runs from the paper's state) and "fitted" (the setup that
/// fits the paper's Tables 3/4 best, see FitSetups), in this order.
std::vector<ReproduceSetup> NamedSetups();

/// A setup by alias (NamedSetups) or by canonical name (CanonicalSetupName). Throws
/// bounds::UsageError listing the aliases otherwise.
ReproduceSetup SetupByName(const std::string& name);

/// Options of the reproduction.
struct ReproduceOptions {
  std::string problem = "endi";
  std::vector<double> deltas{0.5, 0.25};
  std::vector<double> noise_levels{0.0, 0.01, 0.1, 1.0};  ///< used for ebar and qbar
  ReproduceSetup setup;  ///< initial states, horizon, metrics, noise (default: "documented")
  int runs = 20;
  std::uint64_t seed = 1;
  double r = 0.1;
  double alpha = 0.1;
  int threads = 2;
  bool keep_curves = true;
  /// Runs stop as diverged once L(x_k) exceeds this (SimulationOptions::divergence_L); they then
  /// hold their last state in the curves. +inf (the default) runs every run to T.
  double divergence_L = std::numeric_limits<double>::infinity();
  /// Optional progress reporter (not owned): phase "reproduce" counted in runs (cells x runs),
  /// with the detail "cells k/96" (for the seed's grid).
  bounds::Progress* progress = nullptr;
};

/// One cell of Tables 3/4.
struct ReproduceCell {
  Method method = Method::kObc;
  double delta = 0, ebar = 0, qbar = 0;
  double M = 0, D = 0;
  bool has_paper = false;
  double paper_M = 0, paper_D = 0;
  double seconds_per_run = 0;
  int diverged_runs = 0;        ///< runs that left ||x|| <= 1e6 (or exceeded divergence_L)
  std::vector<double> diverged_at;  ///< the time at which each diverged run was stopped
  int runs_L_increased = 0;     ///< runs in which L rose over some sampling interval
  double max_final_norm = 0;    ///< the largest ||x^i(T)|| of the cell
  std::vector<double> times, mean_norm, std_norm;  ///< curves (when keep_curves)
  std::vector<double> mean_of_norms, std_of_norms; ///< the mean-of-norms curves (when keep_curves)
};

/// One entry of Table 2.
struct Table2Row {
  Method method = Method::kObc;
  double delta = 0;
  double seconds_per_run = 0;  ///< ours: mean over the cells of this (method, delta)
  double paper_seconds = 0;
  double speedup = 0;          ///< paper / ours
};

/// A qualitative claim of the seed, counted on the seed's numbers and on ours.
struct Claim {
  std::string id;
  std::string statement;
  int paper_count = 0, ours_count = 0, of = 0;  ///< cells where the claim holds, out of `of`
  bool paper_holds = false, ours_holds = false; ///< holds in every compared cell
  std::string evidence;                         ///< the numbers
};

/// The reproduction's result.
struct ReproduceResult {
  ReproduceSetup setup;  ///< the setup that produced every cell
  std::vector<ReproduceCell> cells;
  std::vector<Table2Row> table2;
  std::vector<Claim> claims;
  double wall_seconds = 0;
  int threads = 1;
  std::string integrator;
};

/// Runs the grid. `progress` (may be empty) is called after each cell with (done, total).
ReproduceResult Reproduce(const ReproduceOptions& options,
                          const std::function<void(int, int)>& progress = {});

/// The distance between our Tables 3/4 under one setup and the paper's.
struct SetupFit {
  ReproduceSetup setup;
  int cells = 0;                       ///< cells compared (with a paper value)
  double median_rel_error_M = 0;       ///< median over the cells of |M - M_paper| / M_paper
  double median_rel_error_D = 0;       ///< the same for D
  double score = 0;                    ///< median_rel_error_M + median_rel_error_D (lower fits better)
  int claims_holding = 0;              ///< the paper's claims that hold in every cell on ours
  int claims_agreeing = 0;             ///< claims where ours_holds == paper_holds
  int claim_cells_holding = 0, claim_cells = 0;  ///< summed over the claims (cells where it holds)
  int claims = 0;
  int diverged_runs = 0;               ///< runs stopped as diverged by the candidate's T, summed over the cells
};

/// Options of FitSetups: the candidates are every combination of these.
struct FitOptions {
  ReproduceOptions base;  ///< grid, runs, seed, r, alpha, threads (its setup is ignored)
  std::vector<InitialKind> initials{InitialKind::kRandom, InitialKind::kFixed};
  std::vector<double> horizons{10, 20, 40, 80};
  std::vector<MetricMean> means{MetricMean::kNormOfMean, MetricMean::kMeanOfNorms};
  std::vector<MetricTime> times{MetricTime::kFinal, MetricTime::kTimeAverage};
  std::vector<bool> noise_on_sphere{false, true};
  /// Runs whose L exceeds this stop as diverged (counted in SetupFit::diverged_runs): they are
  /// far from every paper value and, unstopped, the slowest of the fit.
  double divergence_L = 1e4;
};

/// The fit of every candidate setup, best (lowest score, then most claims) first. One grid is
/// simulated per (initial, noise) up to the longest horizon; the shorter horizons and the metric
/// variants are read from the same runs (the noise depends only on (seed, run, step)).
std::vector<SetupFit> FitSetups(const FitOptions& options);

/// The distance of `cells` (M and D already under the setup) to the paper (exposed for tests).
SetupFit MeasureFit(const ReproduceSetup& setup, const std::vector<ReproduceCell>& cells);

/// Evaluates the seed's qualitative claims on the cells (exposed for tests).
std::vector<Claim> EvaluateClaims(const std::vector<ReproduceCell>& cells);

}  // namespace fbv::verify

#pragma once
/// @file
/// Reproduction of the seed's case study (docs/theory.md 6): 3 methods x delta in {0.5, 0.25} x
/// ebar, qbar in {0, 0.01, 0.1, 1} x 20 initial states, with the seed's Tables 2-4 beside ours and
/// the seed's qualitative claims evaluated on both. Cells run in parallel on the structured
/// (thread-safe) controllers; the same initial states and the same noise for every method.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "verify/simulate.h"

namespace fbv::verify {

/// Options of the reproduction.
struct ReproduceOptions {
  std::string problem = "endi";
  std::vector<double> deltas{0.5, 0.25};
  std::vector<double> noise_levels{0.0, 0.01, 0.1, 1.0};  ///< used for ebar and qbar
  double T = 20.0;
  int runs = 20;
  std::uint64_t seed = 1;
  double r = 0.1;
  double alpha = 0.1;
  int threads = 2;
  bool keep_curves = true;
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
  std::vector<double> times, mean_norm, std_norm;  ///< curves (when keep_curves)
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

/// Evaluates the seed's qualitative claims on the cells (exposed for tests).
std::vector<Claim> EvaluateClaims(const std::vector<ReproduceCell>& cells);

}  // namespace fbv::verify

#pragma once
/// @file
/// JSON documents of the verification commands (schema_version 1): `verify` (lemma checks),
/// `simulate` and `reproduce`. Non-finite numbers are written as null. Deterministic for a given
/// result except for the timing fields (seconds_per_run, wall_seconds, seconds) and
/// "provenance" (reports/provenance.h), which every document carries.

#include <nlohmann/json.hpp>
#include <string>

#include "reports/provenance.h"
#include "verify/lemma_checks.h"
#include "verify/reproduce.h"
#include "verify/simulate.h"

namespace fbv::reports {

/// {"command": "verify", "schema_version": 1, "problem", "method", "parameters", "constants",
///  "checks": [{name, version, inequality, samples, violations, skipped, min_slack, witness,
///  hypotheses_met, hypotheses, status, status_reason, non_finite}], "summary", "provenance"}.
/// summary.outcome and summary.exit_code follow VerifyExitCode: "violated" 1, "not-checked" 2,
/// "no-violation" 0; summary counts the rows by version and status and lists the rows not
/// checked with the reason. There is no "verdict": sampling certifies nothing.
nlohmann::json VerifyToJson(const std::string& problem, const verify::LemmaCheckOptions& options,
                            const verify::LemmaCheckReport& report,
                            const Provenance& provenance = {});

/// Exit status of `bounds-check verify` for a report: 1 when a provable row was violated (its
/// hypotheses hold and a sampled state contradicts it: a bug or a hypothesis the tool does not
/// check); else 2 when no provable row held (every one was not checked: nothing was checked);
/// else 0. Paper rows and rows that were not checked never make it 0 or 1.
int VerifyExitCode(const verify::LemmaCheckReport& report);

/// "no-violation", "violated" or "not-checked" for an exit status of VerifyExitCode.
std::string VerifyOutcome(int exit_code);

/// {"command": "simulate", "schema_version": 1, "problem", "method", "parameters", "M", "D",
///  "seconds_per_run", "integrator", "runs": [{final_norm, max_norm, seconds, diverged, x0,
///  x_final, first_L_increase, L_max, L, samples}], "curves": {"t", "mean_norm", "std_norm",
///  "mean_of_norms", "std_of_norms"}, "provenance"}.
nlohmann::json SimulateToJson(const std::string& problem, const verify::SimulationOptions& options,
                              const verify::SimulationResult& result,
                              const Provenance& provenance = {});

/// The fit of the candidate setups (`reproduce --fit`) and the grid under the best one.
struct ReproduceFitReport {
  std::vector<verify::SetupFit> fits;  ///< best first
  verify::ReproduceResult best;        ///< the grid rerun under fits.front().setup
};

/// {"command": "reproduce", "schema_version": 1, "setup": {name, canonical, description, initial,
///  x0, T, metric_mean, metric_time, noise}, "cells": [{method, delta, ebar, qbar, M, D, paper_M,
///  paper_D, seconds_per_run, diverged_runs, runs_L_increased, max_final_norm, curves?}],
///  "table2": [...], "claims": [...], "fit"?: {"candidates": [...], "best_setup", "best_cells",
///  "best_claims"}, "wall_seconds", "threads", "provenance"}. Every table names its setup.
nlohmann::json ReproduceToJson(const verify::ReproduceOptions& options,
                               const verify::ReproduceResult& result,
                               const Provenance& provenance = {},
                               const ReproduceFitReport* fit = nullptr);

/// Writes `doc` (indented by 2) to `path`, or to stdout when path is "-". Throws
/// bounds::OutputError when the file cannot be created or written.
void WriteJsonTo(const nlohmann::json& doc, const std::string& path);

}  // namespace fbv::reports

#pragma once
/// @file
/// The result document of the main job (`bounds-check --method ... --problem ...`), written by
/// --json and rendered by --report. Deterministic key order (nlohmann::json sorts keys); numbers
/// are lossless doubles; an infinite or NaN end is written as null. Keys (schema_version 1):
///   command ("certify"), schema_version, verdict, reason, method,
///   quantities.<Lhat|Sstar|Lhatstar|LipL|Lipf|Mtilde|shat|lhat|sstar|wbar|A2>
///       .{lo, hi, witness, rigorous_side, rigorous, boxes, seconds, stop, stopped_by, note},
///   budget.{mode, max_boxes_per_search, seconds, stopped_by_seconds, reproducible},
///   counterexample.{x, norm, min_dini, L} (REFUTED only),
///   bounds.<obc|dia|infc>.{paper, provable}.<key>.{lo, hi}, bounds.<method>.rows, .status,
///   certified.{ebar, qbar, delta} (CERTIFIED only), findings, errata, problem, parameters,
///   provenance (reports/provenance.h: tool_version, git_commit, command_line, seeds, tolerances,
///   budgets, machine, phases, wall_seconds; plus certify_seconds), find_S.
/// Additions of schema_minor 1: construction (asked: paper | sublevel | local | best), chosen (the
///   id deciding the verdict), certificates[] (one per construction run, CertificateJson).

#include <nlohmann/json.hpp>
#include <string>

#include "bounds/certify.h"
#include "reports/provenance.h"

namespace fbv::reports {

/// {lo, hi} of an interval (null ends when not finite).
nlohmann::json IntervalJson(const bounds::Interval& x);

/// Additions to schema_version 1 since it was fixed (1: construction, chosen, certificates).
inline constexpr int kCertifySchemaMinor = 1;

/// One entry of `certificates`: construction, title, method, verdict, reason,
/// region.{S, s, c, ell} ({lo, hi} or null), delta, ebar, qbar ({lo, hi} or null), controller,
/// counterexample (null or {x, norm, min_dini, L, in_band, why_in_annulus, refutes}),
/// quantities.<name> (as the top-level quantities), budget.{boxes, stopped_by, reproducible},
/// seconds, findings.
nlohmann::json CertificateJson(const bounds::ConstructionResult& certificate);

/// `budget` of the document: the mode ("boxes", "seconds" or "boxes and seconds"), the box budget
/// of each search, the wall-clock budget (null: none), the searches and sampling passes the clock
/// ended, and whether the numbers are reproducible (none was).
nlohmann::json BudgetJson(const bounds::CertifyResult& result);

/// The document for one certification. The provenance gets the result's phase times (after
/// those in `provenance.phases`), its tolerances and seeds, and wall_seconds = result.seconds when
/// provenance.wall_seconds is 0.
nlohmann::json CertificationJson(const bounds::CertifyResult& result, const Provenance& provenance);

/// The document for --find-S: the certification at S_max (or the best attempt) plus "find_S".
nlohmann::json FindSJson(const bounds::FindSResult& result, const Provenance& provenance);

}  // namespace fbv::reports

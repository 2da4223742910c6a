#pragma once
/// @file
/// Problem files (YAML): a system, its input box and a CLF given as expressions (issue 6).

#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "bounds/problem.h"

namespace fbv::clf {

/// Limits on loading a problem file.
struct LoadLimits {
  /// Loading (YAML, expressions, the mesh, the positive-definiteness check) stops with
  /// LoadBudgetExhausted once this instant has passed. None by default.
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

/// Thrown when loading runs past LoadLimits::deadline. what() reads "FILE: time-limit: ..." and
/// names the step that was running. No problem exists, so nothing can be certified; the main
/// job reports INCONCLUSIVE (time-limit).
class LoadBudgetExhausted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A capability (bounds::FindCapability) of problems loaded from files: the a-priori disturbance
/// bounds `defaults: {ehat: ..., qhat: ...}` (docs/problem_files.md), enclosures of the numbers
/// written; nullopt when the file does not give them (the main job then takes s/8).
class FileDisturbanceDefaults {
 public:
  virtual ~FileDisturbanceDefaults() = default;
  virtual std::optional<bounds::Interval> default_ehat() const = 0;
  virtual std::optional<bounds::Interval> default_qhat() const = 0;
};

/// Loads and compiles the problem file at `path`. Throws bounds::InputError naming file, line and
/// column for every defect (syntax, unknown names, dimensions, non-box input set, empty lambda
/// range, non-finite literals, a CLF that is not positive definite).
///
/// File format (YAML; every expression follows the grammar of clf/expression.h):
///
///     name: pendulum                       # optional (default: the file name)
///     state: [x1, x2]                      # state names, n >= 1
///     input: [u]                           # input names, m >= 1
///     input_box: [[-1, 1]]                 # U, one [lower, upper] per input (ends that are not
///                                          #   doubles, e.g. 0.1 or pi, are enclosed inward)
///     parameters: {a: 0.5}                 # constants (may use pi and earlier parameters)
///     dynamics: [x2, -a*sin(x1) + u]       # f(x, u), one expression per state
///     clf:                                 # one of four forms:
///       expression: x1^2 + x1*x2 + x2^2    #  (1) L(x)
///       # min_over: {name: lam, range: [0, 2*pi]}   (2) L(x) = min over lam of expression,
///       # let: {c: cos(lam)}                            with optional let-bound names
///       # piecewise_affine: mesh.txt                  (3) a PWA CLF (clf/pwa_clf.h); the path
///                                          #     is relative to the problem file
///       # quadratic: [[2, 1], [1, 2]]               (4) L(x) = x^T P x, P symmetric positive
///                                          #     definite (checked by an interval Cholesky)
///     defaults: {S: 1.0, s: 0.4, delta: 0.1, r: 0.1, alpha: 0.1}   # optional; also ehat, qhat
///
/// The full reference, with the grammar and the function list, is docs/problem_files.md.
///
/// The result is a complete bounds::Problem: f over double and intervals, JacobianFx through
/// forward-mode duals, InputMatrix when f is affine in u (detected structurally), and L with its
/// Clarke-gradient enclosures (min-type CLFs through clf::MinTypeProblem; a range end that is not a
/// double, such as 0.1 or 2*pi, is enclosed outward for lower bounds of the minimum and inward for
/// its upper bounds and double values, docs/theory.md 2.3). Positive
/// definiteness is checked on load: L(0) = 0 (rigorously: 0 lies in the enclosure of L at the
/// point 0) and L > 0 at 400+ sampled nonzero states of the ball of radius S.
/// The file must be UTF-8 text, and no mapping may repeat a key.
std::unique_ptr<bounds::Problem> LoadProblemFile(const std::string& path, const LoadLimits& limits = {});

/// As LoadProblemFile, from the text of a file; `path` names it in messages and locates files
/// it references (piecewise_affine meshes).
std::unique_ptr<bounds::Problem> LoadProblemText(const std::string& text, const std::string& path,
                                                 const LoadLimits& limits = {});

}  // namespace fbv::clf

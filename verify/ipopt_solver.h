#pragma once
/// @file
/// A small, Ipopt-free interface to Ipopt (its TNLP interface lives in ipopt_solver.cc only).
///
/// Ipopt 3.11 is not thread-safe (toolchain.md section 5: two concurrent solves crash), so every
/// solve takes one process-wide mutex. Ipopt is configured silently (print_level 0, sb yes), never
/// reads ./ipopt.opt (Initialize("")), uses MUMPS (the only linear solver of the Debian build) and
/// an exact Hessian (central differences of the objective gradient). Its answers are candidates only; nothing is certified from them.

#include <Eigen/Core>
#include <functional>
#include <optional>

namespace fbv::verify {

/// min_x objective(x) subject to lower <= x <= upper and, optionally, ||x - sphere_center|| = sphere_radius.
struct NlpProblem {
  /// Objective value at x; when `grad` is not null, also writes its gradient (size n).
  std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* grad)> objective;
  Eigen::VectorXd lower;  ///< variable bounds (use +-1e19 for none)
  Eigen::VectorXd upper;
  std::optional<Eigen::VectorXd> sphere_center;  ///< set for the Dini-aiming sphere constraint
  double sphere_radius = 0.0;
};

/// Options for one Ipopt solve.
struct IpoptOptions {
  double tol = 1e-9;
  int max_iter = 60;
};

/// The outcome of one solve.
struct NlpResult {
  Eigen::VectorXd x;  ///< final iterate (the start when Ipopt failed before iterating)
  double value = 0.0;
  int status = 0;     ///< Ipopt's ApplicationReturnStatus (0 Solve_Succeeded, 1 acceptable level)
  bool ok = false;    ///< status 0 or 1 and a finite value
};

/// Solves `problem` from `start` with Ipopt, under the global Ipopt mutex.
NlpResult SolveWithIpopt(const NlpProblem& problem, const Eigen::VectorXd& start,
                         const IpoptOptions& options = {});

/// Number of Ipopt solves performed by this process (for reports and benchmarks).
long IpoptSolveCount();

}  // namespace fbv::verify

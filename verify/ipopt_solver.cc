#include "verify/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <malloc.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace fbv::verify {

namespace {

using Ipopt::Index;
using Ipopt::Number;

std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

std::atomic<long> solve_count{0};

class Nlp : public Ipopt::TNLP {
 public:
  Nlp(const NlpProblem& problem, const Eigen::VectorXd& start) : problem_(problem), start_(start) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(start_.size());
    m = problem_.sphere_center ? 1 : 0;
    nnz_jac_g = m * n;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = problem_.lower[i];
      x_u[i] = problem_.upper[i];
    }
    if (m == 1) g_l[0] = g_u[0] = problem_.sphere_radius * problem_.sphere_radius;
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = start_[i];
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj) override {
    obj = problem_.objective(Eigen::Map<const Eigen::VectorXd>(x, n), nullptr);
    return std::isfinite(obj);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    Eigen::VectorXd g(n);
    problem_.objective(Eigen::Map<const Eigen::VectorXd>(x, n), &g);
    for (Index i = 0; i < n; ++i) grad[i] = g[i];
    return g.allFinite();
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    if (m == 1) g[0] = (Eigen::Map<const Eigen::VectorXd>(x, n) - *problem_.sphere_center).squaredNorm();
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* i_row, Index* j_col,
                  Number* values) override {
    if (m == 0) return true;
    for (Index j = 0; j < n; ++j) {
      if (values == nullptr) {
        i_row[j] = 0;
        j_col[j] = j;
      } else {
        values[j] = 2.0 * (x[j] - (*problem_.sphere_center)[j]);
      }
    }
    return true;
  }
  /// Lower triangle of obj_factor * Hessian(objective) + lambda * Hessian(sphere constraint); the
  /// objective's Hessian by central differences of its gradient (symmetrised). Ipopt converges in
  /// far fewer iterations than with its limited-memory approximation.
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda, bool,
              Index, Index* i_row, Index* j_col, Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j) i_row[k] = i, j_col[k] = j, ++k;
      return true;
    }
    Eigen::MatrixXd H(n, n);
    Eigen::VectorXd xp = Eigen::Map<const Eigen::VectorXd>(x, n), gp(n), gm(n);
    for (Index j = 0; j < n; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
      xp[j] = x[j] + h;
      problem_.objective(xp, &gp);
      xp[j] = x[j] - h;
      problem_.objective(xp, &gm);
      xp[j] = x[j];
      H.col(j) = (gp - gm) / (2 * h);
    }
    Index k = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j) {
        double v = obj_factor * 0.5 * (H(i, j) + H(j, i));
        if (m == 1 && i == j) v += 2.0 * lambda[0];
        values[k++] = v;
      }
    return H.allFinite();
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    value_ = obj;
  }

  const Eigen::VectorXd& solution() const { return solution_; }
  double value() const { return value_; }

 private:
  const NlpProblem& problem_;
  Eigen::VectorXd start_;
  Eigen::VectorXd solution_;
  double value_ = 0.0;
};

Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeApplication(const IpoptOptions& options) {
  // MUMPS allocates and frees its workspace at every factorisation; with glibc's default
  // thresholds each solve then grows and trims the heap (page faults dominated the profile).
  static const bool heap_tuned = [] {
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    return true;
  }();
  (void)heap_tuned;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("linear_solver", "mumps");
  app->Options()->SetStringValue("hessian_approximation", "exact");
  app->Options()->SetNumericValue("tol", options.tol);
  app->Options()->SetIntegerValue("max_iter", options.max_iter);
  // Initialize("") keeps Ipopt from reading ./ipopt.opt (toolchain.md section 5).
  if (app->Initialize("") != Ipopt::Solve_Succeeded)
    throw std::runtime_error("SolveWithIpopt: Ipopt failed to initialise");
  return app;
}

}  // namespace

NlpResult SolveWithIpopt(const NlpProblem& problem, const Eigen::VectorXd& start,
                         const IpoptOptions& options) {
  if (problem.lower.size() != start.size() || problem.upper.size() != start.size())
    throw std::invalid_argument("SolveWithIpopt: bounds and start have different sizes");
  std::lock_guard<std::mutex> lock(IpoptMutex());
  static Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  static IpoptOptions app_options{-1.0, -1};
  if (!Ipopt::IsValid(app) || app_options.tol != options.tol ||
      app_options.max_iter != options.max_iter) {
    app = MakeApplication(options);
    app_options = options;
  }
  Ipopt::SmartPtr<Nlp> nlp = new Nlp(problem, start);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  ++solve_count;
  NlpResult result;
  result.status = static_cast<int>(status);
  if (nlp->solution().size() == start.size()) {
    result.x = nlp->solution();
    result.value = nlp->value();
  } else {
    result.x = start;
    result.value = problem.objective(start, nullptr);
  }
  result.ok = (status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level) &&
              std::isfinite(result.value);
  return result;
}

long IpoptSolveCount() { return solve_count.load(); }

}  // namespace fbv::verify

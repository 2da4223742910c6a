#include "verify/controllers.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>

#include "bounds/decay.h"
#include "bounds/errors.h"
#include "verify/endi_obc.h"
#include "verify/ipopt_solver.h"

namespace fbv::verify {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Box {
  Vec lo, hi;
};

Box InputBox(const bounds::Problem& problem) {
  const auto& ubox = problem.input_box();
  Box box{Vec(ubox.size()), Vec(ubox.size())};
  for (size_t i = 0; i < ubox.size(); ++i) {
    box.lo[i] = ubox[i].lower();
    box.hi[i] = ubox[i].upper();
  }
  return box;
}

Vec Clip(const Vec& u, const Box& box) { return u.cwiseMax(box.lo).cwiseMin(box.hi); }

/// Grid over the box, then a compass (pattern) search from the best grid point. Thread-safe.
template <typename Fn>
Vec MinimizeOverBox(const Fn& fn, const Box& box, const Vec& warm, double* value) {
  const int m = static_cast<int>(box.lo.size());
  const int k = m <= 2 ? 11 : (m == 3 ? 7 : (m == 4 ? 5 : 3));
  long total = 1;
  for (int i = 0; i < m; ++i) total *= k;
  Vec best = (box.lo + box.hi) / 2;
  double best_value = fn(best);
  Vec u(m);
  for (long idx = 0; idx < total; ++idx) {
    long rest = idx;
    for (int i = 0; i < m; ++i) {
      const int j = static_cast<int>(rest % k);
      rest /= k;
      u[i] = box.lo[i] + (box.hi[i] - box.lo[i]) * j / (k - 1);
    }
    const double v = fn(u);
    if (v < best_value) best_value = v, best = u;
  }
  if (warm.size() == m) {
    const Vec w = Clip(warm, box);
    const double v = fn(w);
    if (v < best_value) best_value = v, best = w;
  }
  Vec step = (box.hi - box.lo) / (2.0 * (k - 1));
  const double min_step = 1e-11 * std::max(1.0, (box.hi - box.lo).maxCoeff());
  while (step.maxCoeff() > min_step) {
    bool improved = false;
    for (int i = 0; i < m; ++i) {
      for (int sign : {-1, 1}) {
        Vec trial = best;
        trial[i] = std::clamp(trial[i] + sign * step[i], box.lo[i], box.hi[i]);
        const double v = fn(trial);
        if (v < best_value) best_value = v, best = trial, improved = true;
      }
    }
    if (!improved) step /= 2;
  }
  *value = best_value;
  return best;
}

/// Deterministic pseudo-random unit directions (the same for every call), computed once per
/// (n, count): seeding a mt19937_64 on every controller call cost more than the directions.
const std::vector<Vec>& FixedDirections(int n, int count) {
  static std::mutex mutex;
  static std::map<std::pair<int, int>, std::vector<Vec>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto [it, inserted] = cache.try_emplace({n, count});
  if (inserted) {
    std::mt19937_64 rng(0x5eed + n);
    std::normal_distribution<double> normal;
    for (int c = 0; c < count; ++c) {
      Vec d(n);
      for (int i = 0; i < n; ++i) d[i] = normal(rng);
      it->second.push_back(d.normalized());
    }
  }
  return it->second;
}

/// Projected descent on the sphere ||z - x|| = r from z0 (Armijo backtracking, retraction by
/// normalisation).
Vec SphereDescent(const bounds::Problem& problem, const Vec& x, double r, Vec z, double* value) {
  Vec g;
  double f = EvalLWithGradient(problem, z, &g);
  double t = r / std::max(1e-12, g.norm());
  for (int iter = 0; iter < 100; ++iter) {
    const Vec v = z - x;
    const Vec gt = g - (g.dot(v) / (r * r)) * v;
    const double gn2 = gt.squaredNorm();
    if (gn2 < 1e-26) break;
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls) {
      const Vec trial = x + r * (v - t * gt).normalized();
      const double ft = problem.L(trial);
      if (ft <= f - 1e-4 * t * gn2) {
        z = trial;
        accepted = true;
        break;
      }
      t /= 2;
    }
    if (!accepted) break;
    const double previous = f;
    f = EvalLWithGradient(problem, z, &g);
    t *= 2.5;
    if (previous - f < 1e-15 * std::max(1.0, std::abs(f))) break;
  }
  *value = f;
  return z;
}

/// Gradient descent with backtracking on Phi(y) = L(y) + ||y - x||^2 / (2 alpha^2).
Vec ProxDescent(const bounds::Problem& problem, const Vec& x, double alpha, Vec y, double* value) {
  const double a2 = alpha * alpha;
  const auto phi = [&](const Vec& yy, Vec* grad) {
    Vec g;
    const double l = EvalLWithGradient(problem, yy, grad ? &g : nullptr);
    if (grad) *grad = g + (yy - x) / a2;
    return l + (yy - x).squaredNorm() / (2 * a2);
  };
  Vec g;
  double f = phi(y, &g);
  double t = a2 / 2;
  const double gtol2 = 1e-20 * (1 + (y - x).squaredNorm() / (a2 * a2));
  for (int iter = 0; iter < 3000; ++iter) {
    const double gn2 = g.squaredNorm();
    if (gn2 < gtol2) break;
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls) {
      const Vec trial = y - t * g;
      const double ft = phi(trial, nullptr);
      if (ft <= f - 1e-4 * t * gn2) {
        y = trial;
        accepted = true;
        break;
      }
      t /= 2;
    }
    if (!accepted) break;
    const double f_old = f;
    f = phi(y, &g);
    // Armijo's required decrease falls below the rounding of f near the minimiser: stop once a step
    // gains no more than rounding noise instead of accepting steps that do nothing.
    if (f_old - f <= 1e-15 * (1 + std::abs(f))) break;
    t *= 2.0;
  }
  *value = f;
  return y;
}

/// d/du of f(x, u) (n x m): G(x) for control-affine f, central differences otherwise.
bounds::Mat InputJacobian(const bounds::Problem& problem, const Vec& x, const Vec& u) {
  if (problem.control_affine()) return problem.InputMatrix(x);
  bounds::Mat J(problem.n(), problem.m());
  for (int j = 0; j < problem.m(); ++j) {
    const double h = 1e-7 * std::max(1.0, std::abs(u[j]));
    Vec up = u, um = u;
    up[j] += h;
    um[j] -= h;
    J.col(j) = (problem.F(x, up) - problem.F(x, um)) / (2 * h);
  }
  return J;
}

std::vector<Vec> BoxStarts(const Box& box, const Vec& warm) {
  std::vector<Vec> starts;
  if (warm.size() == box.lo.size()) starts.push_back(Clip(warm, box));
  const Vec centre = (box.lo + box.hi) / 2;
  starts.push_back(centre);
  const int m = static_cast<int>(box.lo.size());
  if (m <= 3) {
    for (int mask = 0; mask < (1 << m); ++mask) {
      Vec v(m);
      // Vertices pulled 10 % toward the centre: interior points keep Ipopt's barrier well-posed.
      for (int i = 0; i < m; ++i) v[i] = (mask >> i & 1) ? box.hi[i] : box.lo[i];
      starts.push_back(centre + 0.9 * (v - centre));
    }
  }
  return starts;
}

class FeedbackImpl final : public Controller {
 public:
  FeedbackImpl(const bounds::Problem& problem, Method method, const ControllerParams& params)
      : problem_(problem), method_(method), params_(params) {}

  ControlStep Compute(const Vec& x) override {
    ControlStep step;
    switch (method_) {
      case Method::kDia: {
        step.z_star = DiniAimPoint(problem_, x, params_.r, params_.path, params_.extra_starts,
                                   warm_, &step.V_r);
        warm_ = (step.z_star - x) / params_.r;
        step.u = MinimizeLinearOverU(problem_, x, x - step.z_star, params_.path, &step.objective);
        break;
      }
      case Method::kObc: {
        step.u = ObcInput(problem_, x, params_.delta, params_.path, warm_, &step.objective);
        warm_ = step.u;
        break;
      }
      case Method::kInfc: {
        step.y_alpha = InfConvolutionPoint(problem_, x, params_.alpha, params_.path,
                                           params_.extra_starts, warm_, &step.L_alpha);
        warm_ = step.y_alpha - x;
        step.zeta = (x - step.y_alpha) / (params_.alpha * params_.alpha);
        step.u = MinimizeLinearOverU(problem_, step.y_alpha, step.zeta, params_.path,
                                     &step.objective);
        break;
      }
    }
    return step;
  }
  void Reset() override { warm_.resize(0); }

 private:
  const bounds::Problem& problem_;
  Method method_;
  ControllerParams params_;
  Vec warm_;
};

}  // namespace

std::string MethodName(Method method) {
  switch (method) {
    case Method::kDia: return "dia";
    case Method::kObc: return "obc";
    case Method::kInfc: return "infc";
  }
  return "?";
}

Method ParseMethod(const std::string& name) {
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "dia") return Method::kDia;
  if (lower == "obc") return Method::kObc;
  if (lower == "infc") return Method::kInfc;
  throw bounds::UsageError("unknown method '" + name + "' (expected dia, obc or infc)");
}

std::vector<Method> AllMethods() { return {Method::kDia, Method::kObc, Method::kInfc}; }

std::string SolverPathName(SolverPath path) {
  return path == SolverPath::kStructured ? "structured" : "ipopt";
}

std::unique_ptr<Controller> MakeController(const bounds::Problem& problem, Method method,
                                           const ControllerParams& params) {
  if (!(params.delta > 0) || !(params.r > 0) || !(params.alpha > 0))
    throw bounds::UsageError("controller parameters delta, r and alpha must be positive");
  return std::make_unique<FeedbackImpl>(problem, method, params);
}

double EvalLWithGradient(const bounds::Problem& problem, const Vec& x, Vec* grad) {
  if (grad == nullptr) return problem.L(x);
  const bounds::ClfPoint p = problem.EvalL(x);
  if (!p.active_gradients.empty()) {
    *grad = p.active_gradients.front();
    return p.value;
  }
  grad->resize(x.size());
  for (int i = 0; i < x.size(); ++i) {
    const double h = 1e-7 * std::max(1.0, std::abs(x[i]));
    Vec xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    (*grad)[i] = (problem.L(xp) - problem.L(xm)) / (2 * h);
  }
  return p.value;
}

Vec MinimizeLinearOverU(const bounds::Problem& problem, const Vec& x, const Vec& g,
                        SolverPath path, double* value) {
  const Box box = InputBox(problem);
  const auto objective = [&](const Vec& u) { return g.dot(problem.F(x, u)); };
  if (path == SolverPath::kStructured) {
    if (problem.control_affine()) {
      const bounds::InputMinimum mi = bounds::MinimizeOverInputs(problem, x, g);
      *value = mi.value;
      return mi.u;
    }
    return MinimizeOverBox(objective, box, Vec(), value);
  }
  NlpProblem nlp;
  nlp.lower = box.lo;
  nlp.upper = box.hi;
  nlp.objective = [&](const Vec& u, Vec* grad) {
    if (grad) *grad = InputJacobian(problem, x, u).transpose() * g;
    return objective(u);
  };
  Vec best;
  double best_value = kInf;
  // Linear in u for control-affine f (one start suffices); otherwise start from every vertex.
  std::vector<Vec> starts = BoxStarts(box, Vec());
  if (problem.control_affine()) starts.resize(1);
  for (const Vec& s : starts) {
    const NlpResult r = SolveWithIpopt(nlp, s);
    const Vec u = Clip(r.x, box);
    const double v = objective(u);
    if (v < best_value) best_value = v, best = u;
  }
  *value = best_value;
  return best;
}

Vec DiniAimPoint(const bounds::Problem& problem, const Vec& x, double r, SolverPath path,
                 int extra_starts, const Vec& warm, double* value) {
  const int n = static_cast<int>(x.size());
  std::vector<Vec> dirs;
  if (warm.size() == n && warm.norm() > 0) dirs.push_back(warm.normalized());
  Vec g;
  EvalLWithGradient(problem, x, &g);
  if (g.norm() > 0) dirs.push_back(-g.normalized());
  if (x.norm() > 0) dirs.push_back(-x.normalized());
  for (const Vec& d : FixedDirections(n, extra_starts)) dirs.push_back(d);
  if (dirs.empty()) dirs.push_back(Vec::Unit(n, 0));
  Vec best;
  double best_value = kInf;
  if (path == SolverPath::kStructured) {
    for (const Vec& d : dirs) {
      double v = 0;
      const Vec z = SphereDescent(problem, x, r, x + r * d, &v);
      if (v < best_value) best_value = v, best = z;
    }
  } else {
    NlpProblem nlp;
    nlp.lower = Vec::Constant(n, -1e19);
    nlp.upper = Vec::Constant(n, 1e19);
    nlp.sphere_center = x;
    nlp.sphere_radius = r;
    nlp.objective = [&](const Vec& z, Vec* grad) { return EvalLWithGradient(problem, z, grad); };
    for (const Vec& d : dirs) {
      const NlpResult res = SolveWithIpopt(nlp, x + r * d);
      // Project back onto the sphere (Ipopt satisfies the constraint only to its tolerance).
      const Vec z = x + r * (res.x - x).normalized();
      const double v = problem.L(z);
      if (v < best_value) best_value = v, best = z;
    }
  }
  *value = best_value;
  return best;
}

Vec InfConvolutionPoint(const bounds::Problem& problem, const Vec& x, double alpha,
                        SolverPath path, int extra_starts, const Vec& warm, double* value) {
  const int n = static_cast<int>(x.size());
  const double a2 = alpha * alpha;
  Vec g;
  const double Lx = EvalLWithGradient(problem, x, &g);
  const double radius = alpha * std::sqrt(2 * std::max(0.0, Lx));
  const auto into_ball = [&](const Vec& offset) {
    const double norm = offset.norm();
    return norm > radius && norm > 0 ? Vec(offset * (radius / norm)) : offset;
  };
  std::vector<Vec> starts{x, x + into_ball(-a2 * g)};
  if (warm.size() == n) starts.push_back(x + into_ball(warm));
  for (const Vec& d : FixedDirections(n, extra_starts)) starts.push_back(x + 0.5 * radius * d);
  Vec best = x;
  double best_value = Lx;
  const auto phi = [&](const Vec& y) { return problem.L(y) + (y - x).squaredNorm() / (2 * a2); };
  if (path == SolverPath::kStructured) {
    for (const Vec& s : starts) {
      double v = 0;
      const Vec y = ProxDescent(problem, x, alpha, s, &v);
      if (v < best_value) best_value = v, best = y;
    }
  } else {
    NlpProblem nlp;
    nlp.lower = x.array() - radius;
    nlp.upper = x.array() + radius;
    nlp.objective = [&](const Vec& y, Vec* grad) {
      Vec gl;
      const double l = EvalLWithGradient(problem, y, grad ? &gl : nullptr);
      if (grad) *grad = gl + (y - x) / a2;
      return l + (y - x).squaredNorm() / (2 * a2);
    };
    for (const Vec& s : starts) {
      const NlpResult res = SolveWithIpopt(nlp, s.cwiseMax(nlp.lower).cwiseMin(nlp.upper));
      const double v = phi(res.x);
      if (v < best_value) best_value = v, best = res.x;
    }
  }
  *value = best_value;
  return best;
}

bool HasObcReduction(const bounds::Problem& problem) { return IsEndiProblem(problem); }

Vec ObcInput(const bounds::Problem& problem, const Vec& x, double delta, SolverPath path,
             const Vec& warm, double* value) {
  const Box box = InputBox(problem);
  const auto objective = [&](const Vec& u) { return problem.L(x + delta * problem.F(x, u)); };
  if (path == SolverPath::kStructured) {
    if (IsEndiProblem(problem)) return EndiObcInput(x, delta, value);
    return MinimizeOverBox(objective, box, warm, value);
  }
  NlpProblem nlp;
  nlp.lower = box.lo;
  nlp.upper = box.hi;
  nlp.objective = [&](const Vec& u, Vec* grad) {
    const Vec xe = x + delta * problem.F(x, u);
    if (grad == nullptr) return problem.L(xe);
    Vec gl;
    const double l = EvalLWithGradient(problem, xe, &gl);
    *grad = delta * InputJacobian(problem, x, u).transpose() * gl;
    return l;
  };
  Vec best;
  double best_value = kInf;
  for (const Vec& s : BoxStarts(box, warm)) {
    const NlpResult r = SolveWithIpopt(nlp, s);
    const Vec u = Clip(r.x, box);
    const double v = objective(u);
    if (v < best_value) best_value = v, best = u;
  }
  *value = best_value;
  return best;
}

double PointwiseDecay(const bounds::Problem& problem, const Vec& x, Vec* u_out) {
  const bounds::ClfPoint p = problem.EvalL(x);
  std::vector<Vec> grads = p.active_gradients;
  if (grads.empty()) {
    Vec g;
    EvalLWithGradient(problem, x, &g);
    grads.push_back(g);
  }
  double best = kInf;
  Vec best_u;
  for (const Vec& g : grads) {
    double v = 0;
    const Vec u = MinimizeLinearOverU(problem, x, g, SolverPath::kStructured, &v);
    if (v < best) best = v, best_u = u;
  }
  if (u_out) *u_out = best_u;
  return -best;
}

}  // namespace fbv::verify

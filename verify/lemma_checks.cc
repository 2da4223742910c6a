#include "verify/lemma_checks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>

#include "verify/sampling.h"
#include "verify/simulate.h"

namespace fbv::verify {

namespace {

/// Everything the rows need at one state x with its noise (e, q).
struct Context {
  Vec x, e, q;
  double Lx = 0;
  // Nominal state feedback u0 = kappa(x).
  ControlStep step0;
  Vec xE;          // x + delta f(x, u0)
  double A = 0;    // L(xE) - L(x)
  Vec xplus0;      // true flow, u0, q = 0
  Vec xplus_q;     // true flow, u0, q
  // Feedback from the measurement: u = kappa(x + e).
  ControlStep step_hat;
  double A_hat = 0;  // L(xhat + delta f(xhat, u)) - L(xhat)
  double Lxhat = 0;
  Vec xplus;       // true flow from x, u = kappa(xhat), q
};

/// The configuration-level conditions of a row: the text shown, the failing ones, and whether
/// all hold. A NaN never satisfies a condition.
struct Hypotheses {
  std::string text, unmet;
  bool met = true;

  /// lhs <= rhs, printed as "text: lhs <= rhs (holds|FAILS)".
  Hypotheses& LessEq(const std::string& name, double lhs, double rhs) {
    return Add(name, Format(lhs) + " <= " + Format(rhs), lhs <= rhs);
  }
  /// lhs < rhs.
  Hypotheses& Less(const std::string& name, double lhs, double rhs) {
    return Add(name, Format(lhs) + " < " + Format(rhs), lhs < rhs);
  }
  /// 0 < value < inf, printed with the value itself: "wbar > 0: wbar = -9.99e+06 (FAILS)".
  Hypotheses& Positive(const std::string& name, const std::string& symbol, double value) {
    return Add(name, symbol + " = " + Format(value), value > 0 && std::isfinite(value));
  }
  /// Every value finite: "LipL, Lipf finite: LipL = nan, ... (FAILS)".
  Hypotheses& Finite(const std::vector<std::pair<std::string, double>>& values) {
    std::string names, shown;
    bool ok = true;
    for (const auto& [symbol, v] : values) {
      names += (names.empty() ? "" : ", ") + symbol;
      shown += (shown.empty() ? "" : ", ") + symbol + " = " + Format(v);
      ok = ok && std::isfinite(v);
    }
    return Add(names + " finite", shown, ok);
  }
  /// A condition that is part of the statement but not checked here.
  Hypotheses& Assumed(const std::string& what) {
    text += what + ": assumed, not checked; ";
    return *this;
  }
  /// A condition that fails by construction.
  Hypotheses& Fails(const std::string& what) { return Add(what, "", false); }
  Hypotheses& Note(const std::string& what) {
    text += what + "; ";
    return *this;
  }
  Hypotheses operator+(const Hypotheses& other) const {
    Hypotheses h = *this;
    h.text += other.text;
    h.unmet += (h.unmet.empty() || other.unmet.empty() ? "" : "; ") + other.unmet;
    h.met = h.met && other.met;
    return h;
  }

 private:
  static std::string Format(double v) {
    std::ostringstream os;
    os.precision(6);
    os << v;
    return os.str();
  }
  Hypotheses& Add(const std::string& name, const std::string& values, bool ok) {
    const std::string item = name + (values.empty() ? "" : ": " + values) + (ok ? " (holds)" : " (FAILS)");
    text += item + "; ";
    if (!ok) unmet += (unmet.empty() ? "" : "; ") + item;
    met = met && ok;
    return *this;
  }
};

struct Row {
  std::string name, version, inequality;
  /// (lhs, rhs) at the context, or nullopt when the per-state precondition fails.
  std::function<std::optional<std::pair<double, double>>(const Context&)> eval;
  Hypotheses hypotheses;
};

/// The status of a row from its hypotheses and counts (see CheckStatus).
void SetStatus(CheckResult& r, const Hypotheses& h) {
  r.hypotheses_met = h.met;
  r.hypotheses = h.text;
  if (!h.met) {
    r.status = CheckStatus::kNotChecked;
    r.status_reason = "hypotheses unmet: " + h.unmet;
  } else if (r.samples == 0) {
    r.status = CheckStatus::kNotChecked;
    r.status_reason = r.skipped > 0 ? "no state evaluated: the per-state precondition failed at all " +
                                          std::to_string(r.skipped) + " sampled states"
                                    : "no state evaluated";
  } else if (r.violations > 0) {
    r.status = CheckStatus::kViolated;
    r.status_reason = std::to_string(r.violations) + " of " + std::to_string(r.samples) + " states violate it";
    if (r.non_finite > 0) r.status_reason += " (" + std::to_string(r.non_finite) + " with a non-finite side)";
  } else {
    r.status = CheckStatus::kHeld;
    r.status_reason.clear();
  }
}

}  // namespace

std::string ToString(CheckStatus status) {
  switch (status) {
    case CheckStatus::kHeld: return "held";
    case CheckStatus::kViolated: return "violated";
    case CheckStatus::kNotChecked: return "not-checked";
  }
  return "not-checked";
}

LemmaCheckTally Tally(const LemmaCheckReport& report) {
  LemmaCheckTally t;
  for (const CheckResult& c : report.checks) {
    const bool held = c.status == CheckStatus::kHeld, violated = c.status == CheckStatus::kViolated;
    if (c.version == "provable") {
      ++t.provable;
      t.provable_held += held;
      t.provable_violated += violated;
      if (!held && !violated) {
        ++t.provable_not_checked;
        t.provable_not_checked_with_violations += c.violations > 0;
        if (t.first_provable_not_checked.empty()) {
          // The first reason only: "Lemma 1 (provable): hypotheses unmet: wbar > 0: wbar = -2 (FAILS); ...".
          const size_t cut = c.status_reason.find("; ");
          t.first_provable_not_checked = c.name + " (provable): " + c.status_reason.substr(0, cut) +
                                         (cut == std::string::npos ? "" : "; ...");
        }
      }
    } else {
      ++t.paper;
      t.paper_held += held;
      t.paper_violated += violated;
      t.paper_not_checked += !held && !violated;
      t.paper_with_violations += c.violations > 0;
    }
  }
  return t;
}

double SeedCombinedQbar(double wbar, double LipL, double Lipf, double delta) {
  return (wbar / (delta * LipL)) * (delta / 8 - (1 + delta * Lipf) / 16);
}

DiaFeasibility DiaRemark1(const LemmaConstants& k, double r, bool printed_a1) {
  const double c = k.wbar / 2;
  const double M = k.Mtilde + c / (2 * k.LipL);
  const double a1 = M * M * (printed_a1 ? k.LipL : k.Lipf);
  const double a2 = M * (M + r * k.Lipf);
  const double a3 = c * r / (4 * k.LipL);
  DiaFeasibility f;
  f.root = a1 > 0 ? (std::sqrt(a2 * a2 + 4 * a1 * a3) - a2) / (2 * a1) : a3 / a2;
  f.delta_min = 4 * k.LipL * r / k.wbar;
  return f;
}

LemmaCheckReport RunLemmaChecks(const bounds::Problem& problem, const LemmaConstants& k,
                                const LemmaCheckOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = problem.n();
  const double delta = opt.controller.delta, r = opt.controller.r, alpha = opt.controller.alpha;
  const double a2 = alpha * alpha;
  const double ebar = opt.ebar, qbar = opt.qbar;
  const double LipL = k.LipL, Lipf = k.Lipf, Mt = k.Mtilde, wbar = k.wbar;
  const double chi = opt.chi >= 0 ? opt.chi : delta * wbar / (4 * LipL * (2 + delta * Lipf));
  const ControllerParams cp = opt.controller;
  const SolverPath path = cp.path;

  const auto L = [&](const Vec& x) { return problem.L(x); };
  const auto flow = [&](const Vec& x, const Vec& u, const Vec& q) {
    return FlowOneStep(problem, x, u, q, delta, Integrator::kAuto);
  };
  const auto feedback = [&](const Vec& x) {
    auto c = MakeController(problem, opt.method, cp);
    return c->Compute(x);
  };
  const auto V_r = [&](const Vec& x, const Vec& hint) {
    double v = 0;
    DiniAimPoint(problem, x, r, path, cp.extra_starts, hint, &v);
    return v;
  };
  const auto L_alpha = [&](const Vec& x, const Vec& hint) {
    double v = 0;
    InfConvolutionPoint(problem, x, alpha, path, cp.extra_starts, hint, &v);
    return v;
  };

  const auto make_context = [&](const Vec& x, const Vec& e, const Vec& q) {
    if (opt.poll) opt.poll();
    Context c;
    c.x = x, c.e = e, c.q = q;
    c.Lx = L(x);
    c.step0 = feedback(x);
    c.xE = x + delta * problem.F(x, c.step0.u);
    c.A = L(c.xE) - c.Lx;
    c.xplus0 = flow(x, c.step0.u, Vec::Zero(n));
    c.xplus_q = flow(x, c.step0.u, q);
    const Vec xhat = x + e;
    c.step_hat = (e.norm() == 0) ? c.step0 : feedback(xhat);
    c.Lxhat = L(xhat);
    c.A_hat = L(xhat + delta * problem.F(xhat, c.step_hat.u)) - c.Lxhat;
    c.xplus = flow(x, c.step_hat.u, q);
    return c;
  };

  // ---- Configuration-level hypotheses. ----
  // sampling: the states are drawn in sstar < |x| <= Sstar. ball: the constants the row uses are
  // finite on a ball that contains every point the row touches. decay: the bound has -wbar.
  Hypotheses sampling;
  sampling.Less("sampled annulus not empty: sstar < Sstar", k.sstar, k.Sstar);
  Hypotheses ball;
  ball.Finite({{"LipL", LipL}, {"Lipf", Lipf}, {"Mtilde", Mt}});
  ball.LessEq(opt.method == Method::kObc    ? "Rc fixed point: max{delta (Mtilde+qbar), ebar} <= Rc - Sstar"
              : opt.method == Method::kDia ? "Rc fixed point: max{delta (Mtilde+qbar), ebar, r} <= Rc - Sstar"
                                           : "Rc fixed point: max{delta (Mtilde+qbar), ebar, ebar + alpha^2 LipL} <= Rc - Sstar",
              EnlargementMargin(opt.method, delta, Mt, ebar, qbar, r, alpha, LipL), k.Rc - k.Sstar);
  Hypotheses decay;
  decay.Positive("wbar > 0", "wbar", wbar);
  const Hypotheses common = decay + Hypotheses()
                                        .LessEq("(H3) delta <= lhat/(4 LipL (Mtilde+qbar))", delta, k.lhat / (4 * LipL * (Mt + qbar)))
                                        .LessEq("(H4) delta (Mtilde+qbar) <= ehat + qhat", delta * (Mt + qbar), k.ehat + k.qhat)
                                        .LessEq("ebar <= sstar/2", ebar, k.sstar / 2);
  const Hypotheses noise_e = Hypotheses().Positive("ebar > 0 (with e = 0 the row is the identity A <= A)", "ebar", ebar);
  const Hypotheses noise_q = Hypotheses().Positive("qbar > 0 (with q = 0 the row is the identity A <= A)", "qbar", qbar);
  Hypotheses chi_ok;
  chi_ok.LessEq("chi >= 0", 0.0, chi);

  const bounds::Problem* prob = &problem;
  std::vector<Row> rows;
  const auto add = [&](std::string name, std::string version, std::string inequality,
                       std::function<std::optional<std::pair<double, double>>(const Context&)> eval,
                       Hypotheses hyp) {
    rows.push_back({std::move(name), std::move(version), std::move(inequality), std::move(eval), std::move(hyp)});
  };
  using P = std::optional<std::pair<double, double>>;
  const double eE = Lipf * (Mt + qbar) * delta * delta / 2 + delta * qbar;  // Euler-vs-flow error

  if (opt.method == Method::kObc) {
    const Hypotheses hyp =
        sampling + ball + common +
        Hypotheses()
            .LessEq("combined: LipL(2+dLipf)ebar + dLipL qbar + LipL Lipf (Mt+qbar) d^2/2 <= d wbar/8",
                    LipL * (2 + delta * Lipf) * ebar + delta * LipL * qbar + LipL * Lipf * (Mt + qbar) * delta * delta / 2,
                    delta * wbar / 8)
            .Assumed("Assumption 2 with nu = wbar/2, mu >= delta");
    const Hypotheses paper_hyp =
        sampling + ball + decay +
        Hypotheses()
            .LessEq("ebar <= d wbar/(4 LipL (1+dLipf))", ebar, delta * wbar / (4 * LipL * (1 + delta * Lipf)))
            .LessEq("qbar <= wbar/(4 LipL)", qbar, wbar / (4 * LipL));
    const Hypotheses a2 = Hypotheses().Assumed("Assumption 2 at x with delta <= mu(wbar/2)");
    const double beta_paper = (ebar == 0 && qbar == 0) ? 0.5 : 0.25;
    add("Lemma 1", "paper", "L(x+) - L(x) <= -beta delta wbar (beta 1/2 nominal, 1/4 with ME or SD)",
        [=](const Context& c) -> P { return std::pair{L(c.xplus) - c.Lx, -beta_paper * delta * wbar}; },
        paper_hyp);
    add("Lemma 1", "provable", "L(x+) - L(x) <= -(3/8) delta wbar under the combined condition",
        [=](const Context& c) -> P { return std::pair{L(c.xplus) - c.Lx, -0.375 * delta * wbar}; }, hyp);
    add("Thm 2 nominal", "paper", "A = L(x + delta f) - L(x) <= -delta wbar/2",
        [=](const Context& c) -> P { return std::pair{c.A, -delta * wbar / 2}; }, sampling + decay + a2);
    add("Thm 2 nominal", "provable", "A <= -beta0 delta wbar, beta0 = 1/2 on Y-tilde (Assumption 2, delta <= mu)",
        [=](const Context& c) -> P { return std::pair{c.A, -delta * wbar / 2}; }, sampling + common + a2);
    add("Thm 2 chi", "paper", "A <= 2 LipL chi - delta wbar/2",
        [=](const Context& c) -> P { return std::pair{c.A, 2 * LipL * chi - delta * wbar / 2}; },
        sampling + ball + decay + chi_ok + a2);
    add("Thm 2 chi", "provable", "A <= LipL chi (2 + delta Lipf) - delta wbar/2 (E8a)",
        [=](const Context& c) -> P { return std::pair{c.A, LipL * chi * (2 + delta * Lipf) - delta * wbar / 2}; },
        sampling + ball + common + chi_ok + Hypotheses().Assumed("x within chi of Y-tilde"));
    add("Thm 2 true flow", "paper", "L(x+) - L(x) <= -delta wbar/2 (the proofs use the Euler point as x+, E9)",
        [=](const Context& c) -> P { return std::pair{L(c.xplus0) - c.Lx, -delta * wbar / 2}; }, sampling + decay + a2);
    add("Thm 2 true flow", "provable", "L(x+) - L(x) <= A + LipL Lipf Mtilde delta^2/2",
        [=](const Context& c) -> P { return std::pair{L(c.xplus0) - c.Lx, c.A + LipL * Lipf * Mt * delta * delta / 2}; },
        sampling + ball);
    add("L3-P1", "paper", "L(xE + delta q) - L(x) <= -delta wbar/2 + delta LipL qbar",
        [=](const Context& c) -> P { return std::pair{L(c.xE + delta * c.q) - c.Lx, -delta * wbar / 2 + delta * LipL * qbar}; },
        paper_hyp);
    add("L3-P1", "provable", "L(xE + delta q) - L(x) <= A + delta LipL |q|",
        [=](const Context& c) -> P { return std::pair{L(c.xE + delta * c.q) - c.Lx, c.A + delta * LipL * c.q.norm()}; },
        sampling + ball + noise_q);
    add("L3-P1 true flow", "provable", "L(x+_q) - L(x) <= A + LipL (delta |q| + Lipf (Mtilde+qbar) delta^2/2)",
        [=](const Context& c) -> P {
          return std::pair{L(c.xplus_q) - c.Lx, c.A + LipL * (delta * c.q.norm() + Lipf * (Mt + qbar) * delta * delta / 2)};
        }, sampling + ball);
    add("L3-P2 B1", "paper", "B1 = L(xhat + delta f(xhat,u)) - L(x) <= -delta wbar/2 + LipL (1 + delta Lipf) ebar",
        [=](const Context& c) -> P { return std::pair{c.A_hat + c.Lxhat - c.Lx, -delta * wbar / 2 + LipL * (1 + delta * Lipf) * ebar}; },
        paper_hyp);
    add("L3-P2 B1", "provable", "B1 <= A(xhat) + LipL |e|",
        [=](const Context& c) -> P { return std::pair{c.A_hat + c.Lxhat - c.Lx, c.A_hat + LipL * c.e.norm()}; },
        sampling + ball + noise_e);
    add("L3-P2 B2", "paper", "B2 = L(x + delta f(x,u)) - L(x), u = kappa(xhat): <= -delta wbar/2 + LipL (1 + delta Lipf) ebar",
        [=](const Context& c) -> P {
          return std::pair{L(c.x + delta * prob->F(c.x, c.step_hat.u)) - c.Lx, -delta * wbar / 2 + LipL * (1 + delta * Lipf) * ebar};
        }, paper_hyp);
    add("L3-P2 B2", "provable", "B2 <= A(xhat) + LipL (2 + delta Lipf) |e| (E11)",
        [=](const Context& c) -> P {
          return std::pair{L(c.x + delta * prob->F(c.x, c.step_hat.u)) - c.Lx, c.A_hat + LipL * (2 + delta * Lipf) * c.e.norm()};
        }, sampling + ball + noise_e);
    add("OBC combined", "paper", "L(x+) - L(x) <= -delta wbar/2 + LipL (1 + delta Lipf) ebar + delta LipL qbar",
        [=](const Context& c) -> P {
          return std::pair{L(c.xplus) - c.Lx, -delta * wbar / 2 + LipL * (1 + delta * Lipf) * ebar + delta * LipL * qbar};
        }, paper_hyp);
    add("OBC combined", "provable",
        "L(x+) - L(x) <= A(xhat) + LipL (2 + delta Lipf) |e| + delta LipL |q| + LipL Lipf (Mtilde+qbar) delta^2/2",
        [=](const Context& c) -> P {
          return std::pair{L(c.xplus) - c.Lx, c.A_hat + LipL * (2 + delta * Lipf) * c.e.norm() + delta * LipL * c.q.norm() +
                                                   LipL * Lipf * (Mt + qbar) * delta * delta / 2};
        }, sampling + ball);
  }

  if (opt.method == Method::kDia) {
    const DiaFeasibility f = DiaRemark1(k, r, false);
    const Hypotheses hyp = sampling + ball + common +
                           Hypotheses()
                               .LessEq("P1: Thm 1 delta_min <= Remark 1 delta-bar root", f.delta_min, f.root)
                               .Fails("a certified (r, delta) for DiA (none exists: P1, docs/theory.md 3.2)");
    const Hypotheses paper_hyp = sampling + ball + decay +
                                 Hypotheses()
                                     .LessEq("r <= delta wbar/(4 LipL)", r, delta * wbar / (4 * LipL))
                                     .LessEq("delta <= delta-bar (Remark 1 root)", delta, f.root);
    add("Lemma 1", "paper", "L(x+) - L(x) <= -delta wbar/4",
        [=](const Context& c) -> P { return std::pair{L(c.xplus) - c.Lx, -delta * wbar / 4}; }, paper_hyp);
    add("Lemma 1", "provable", "L(x+) - L(x) <= -delta wbar/4 (no certified (r, delta): P1)",
        [=](const Context& c) -> P { return std::pair{L(c.xplus) - c.Lx, -delta * wbar / 4}; }, hyp);
    add("DiA-1", "paper", "<theta, v/r> <= D_theta L(z*)/LipL for the decay direction theta at z*",
        [=](const Context& c) -> P {
          const Vec& z = c.step0.z_star;
          if (c.x.norm() <= r) return std::nullopt;  // z* minimises over the ball only if |x| > r
          Vec u;
          const double w = PointwiseDecay(*prob, z, &u);
          if (!(w > 0)) return std::nullopt;  // precondition D_theta L(z*) < 0
          const Vec theta = prob->F(z, u);
          return std::pair{theta.dot(c.x - z) / r, -w / LipL};
        }, sampling + ball);
    add("DiA-1", "provable", "<f(x,u), v>/r <= -(wbar/LipL - Lipf r) (|z*| >= sstar/2, f(z*,U) convex)",
        [=](const Context& c) -> P {
          if (c.x.norm() <= r || c.step0.z_star.norm() < k.sstar / 2 || !prob->control_affine())
            return std::nullopt;
          return std::pair{c.step0.objective / r, -(wbar / LipL - Lipf * r)};
        }, sampling + ball + common);
    add("DiA-2", "paper", "|x+ - z*| <= r (implicit in delta <= delta-bar)",
        [=](const Context& c) -> P { return std::pair{(c.xplus_q - c.step0.z_star).norm(), r}; }, paper_hyp);
    add("DiA-2", "provable", "|x+ - z*|^2 <= r^2 + 2 delta <theta,v> + 2 r eE + (delta Mtilde + eE)^2 (P3)",
        [=](const Context& c) -> P {
          return std::pair{(c.xplus_q - c.step0.z_star).squaredNorm(),
                           r * r + 2 * delta * c.step0.objective + 2 * r * eE + std::pow(delta * Mt + eE, 2)};
        }, sampling + ball);
    add("DiA-3", "paper", "L(z*(x+)) - L(z*(x)) <= -delta wbar/2",
        [=](const Context& c) -> P {
          return std::pair{V_r(c.xplus_q, (c.step0.z_star - c.xplus_q)) - c.step0.V_r, -delta * wbar / 2};
        }, paper_hyp);
    add("DiA-3", "provable", "V_r(x+) - V_r(x) <= 0 when |x+ - z*| <= r",
        [=](const Context& c) -> P {
          if ((c.xplus_q - c.step0.z_star).norm() > r || c.xplus_q.norm() <= r) return std::nullopt;
          return std::pair{V_r(c.xplus_q, (c.step0.z_star - c.xplus_q)) - c.step0.V_r, 0.0};
        }, sampling);
    add("Thm 1", "paper", "L(x+) - L(x) <= 2 LipL r - delta wbar/2 (E6)",
        [=](const Context& c) -> P { return std::pair{L(c.xplus_q) - c.Lx, 2 * LipL * r - delta * wbar / 2}; },
        paper_hyp);
    add("Thm 1", "provable", "L(x+) - L(x) <= LipL r + V_r(x+) - V_r(x)",
        [=](const Context& c) -> P {
          return std::pair{L(c.xplus_q) - c.Lx, LipL * r + V_r(c.xplus_q, (c.step0.z_star - c.xplus_q)) - c.step0.V_r};
        }, sampling + ball);
  }

  if (opt.method == Method::kInfc) {
    const double Z = std::min(LipL, std::sqrt(2 * k.Lhatstar_e) / alpha);
    const double D = std::min(a2 * LipL, alpha * std::sqrt(2 * k.Lhatstar_e));
    const Hypotheses hyp =
        sampling + ball + common +
        Hypotheses()
            .LessEq("I1 ebar <= d wbar/(8(2 LipL + Z d Lipf))", ebar, delta * wbar / (8 * (2 * LipL + Z * delta * Lipf)))
            .LessEq("I2 Z D Lipf <= wbar/8", Z * D * Lipf, wbar / 8)
            .LessEq("I3 4 delta Z Lipf (Mt+qbar) <= wbar", delta * 4 * Z * Lipf * (Mt + qbar), wbar)
            .LessEq("I4 qbar <= wbar/(8 Z)", qbar, wbar / (8 * Z))
            .LessEq("I5 delta <= alpha^2 wbar/(4 (Mt+qbar)^2)", delta, a2 * wbar / (4 * std::pow(Mt + qbar, 2)))
            .LessEq("offset alpha^2 LipL^2/2 <= lhat/8", a2 * LipL * LipL / 2, k.lhat / 8);
    const Hypotheses paper_hyp =
        sampling + ball + decay + Hypotheses().LessEq("ebar <= delta wbar/(16 LipL)", ebar, delta * wbar / (16 * LipL));
    add("Lemma 1", "paper", "L(x+) - L(x) <= -(3/8) delta wbar outside B_s",
        [=](const Context& c) -> P {
          if (c.x.norm() <= k.s) return std::nullopt;
          return std::pair{L(c.xplus) - c.Lx, -0.375 * delta * wbar};
        }, paper_hyp);
    add("Lemma 1", "provable", "L_alpha(x+) - L_alpha(x) <= -(3/8) delta wbar under I1-I5",
        [=](const Context& c) -> P {
          return std::pair{L_alpha(c.xplus, c.step_hat.y_alpha - c.xplus) - L_alpha(c.x, c.step_hat.y_alpha - c.x),
                           -0.375 * delta * wbar};
        }, hyp);
    add("Lemma 4", "paper", "L(x+) - L(x) <= -(3/8) delta wbar outside B_s",
        [=](const Context& c) -> P {
          if (c.x.norm() <= k.s) return std::nullopt;
          return std::pair{L(c.xplus) - c.Lx, -0.375 * delta * wbar};
        }, paper_hyp);
    add("Lemma 4", "provable",
        "L_alpha(x+) - L_alpha(x) <= delta <zeta, f(y,u)> + 2 LipL |e| + |zeta| delta Lipf (|e| + |xhat-y|) + "
        "|zeta| Lipf (Mt+qbar) delta^2/2 + |zeta| delta |q| + delta^2 (Mt+qbar)^2/(2 alpha^2)",
        [=](const Context& c) -> P {
          const ControlStep& s = c.step_hat;
          const double zn = s.zeta.norm();
          const double rhs = delta * s.objective + 2 * LipL * c.e.norm() +
                             zn * delta * Lipf * (c.e.norm() + (c.x + c.e - s.y_alpha).norm()) +
                             zn * Lipf * (Mt + qbar) * delta * delta / 2 + zn * delta * c.q.norm() +
                             delta * delta * std::pow(Mt + qbar, 2) / (2 * a2);
          return std::pair{L_alpha(c.xplus, s.y_alpha - c.xplus) - L_alpha(c.x, s.y_alpha - c.x), rhs};
        }, sampling + ball);
    add("Lemma 4 wbar", "provable", "L_alpha(x+) - L_alpha(x) <= RHS of (InfC-step) with -delta wbar, Z, D",
        [=](const Context& c) -> P {
          if (c.step_hat.y_alpha.norm() < k.sstar / 2) return std::nullopt;
          const double rhs = -delta * wbar + 2 * LipL * ebar + Z * delta * Lipf * (ebar + D) +
                             Z * Lipf * (Mt + qbar) * delta * delta / 2 + Z * delta * qbar +
                             delta * delta * std::pow(Mt + qbar, 2) / (2 * a2);
          return std::pair{L_alpha(c.xplus, c.step_hat.y_alpha - c.xplus) - L_alpha(c.x, c.step_hat.y_alpha - c.x), rhs};
        }, sampling + ball + common);
    add("InfC aux |xhat-y|", "provable", "|xhat - y| <= min(alpha^2 LipL, alpha sqrt(2 L(xhat)))",
        [=](const Context& c) -> P {
          return std::pair{(c.x + c.e - c.step_hat.y_alpha).norm(), std::min(a2 * LipL, alpha * std::sqrt(2 * c.Lxhat))};
        }, sampling + ball);
    add("InfC aux |zeta|", "provable", "|zeta| <= LipL",
        [=](const Context& c) -> P { return std::pair{c.step_hat.zeta.norm(), LipL}; }, sampling + ball);
    add("InfC aux L - L_alpha", "provable", "0 <= L(xhat) - L_alpha(xhat) <= alpha^2 LipL^2/2",
        [=](const Context& c) -> P {
          const double gap = c.Lxhat - c.step_hat.L_alpha;
          // Both sides as one slack: min(gap, bound - gap) >= 0  <=>  lhs = max(-gap, gap - bound) <= 0.
          return std::pair{std::max(-gap, gap - a2 * LipL * LipL / 2), 0.0};
        }, sampling + ball);
    // y is an iterative (inexact) minimiser, so zeta is a gradient of L at y only up to the
    // stationarity residual rho = max_i |zeta - g_i(y)|: then <zeta, f(y,u_zeta)> <=
    // <g_i, f(y,u_w)> + rho |f(y,u_w)|, i.e. -w(y) + rho |f(y,u_w)| (exact minimiser: rho = 0).
    add("InfC aux decay", "provable", "<zeta, f(y,u)> <= -w(y) + rho |f(y,u_w)|",
        [=](const Context& c) -> P {
          const Vec& y = c.step_hat.y_alpha;
          Vec u_w;
          const double w = PointwiseDecay(*prob, y, &u_w);
          double rho = 0.0;
          for (const Vec& g : prob->EvalL(y).active_gradients)
            rho = std::max(rho, (c.step_hat.zeta - g).norm());
          const double excess = u_w.size() == prob->m() ? rho * prob->F(y, u_w).norm() : 0.0;
          return std::pair{c.step_hat.objective, -w + excess};
        }, sampling);
  }

  // ---- Sampling. ----
  std::mt19937_64 rng(opt.seed);
  const double lo = k.sstar, hi = k.Sstar;
  const auto sample_noise = [&](int i) {
    return std::pair{Vec(ebar * NoiseSample(n, opt.seed, i, 0, 0, false)),
                     Vec(qbar * NoiseSample(n, opt.seed, i, 0, 1, false))};
  };
  const double radii[4] = {1.01 * lo, (lo + k.S) / 2, k.S, hi};
  const int n_adv = opt.samples / 3;
  const int n_random = opt.samples - n_adv;

  std::vector<CheckResult> results(rows.size());
  std::vector<std::vector<std::pair<double, int>>> worst(rows.size());  // (slack, state index)
  std::vector<Context> contexts;
  contexts.reserve(n_random);
  const auto record = [&](size_t j, const Context& c, int index) {
    const auto v = rows[j].eval(c);
    if (!v) {
      ++results[j].skipped;
      return;
    }
    const auto [lhs, rhs] = *v;
    // A non-finite side never holds: its slack counts as -inf (an infinite bound is no bound).
    const bool finite = std::isfinite(lhs) && std::isfinite(rhs);
    const double slack = finite ? rhs - lhs : -std::numeric_limits<double>::infinity();
    ++results[j].samples;
    if (!finite) ++results[j].non_finite;
    if (!(slack >= -opt.tol * (1 + std::abs(lhs) + std::abs(rhs)))) ++results[j].violations;
    if (slack < results[j].min_slack || results[j].witness.size() == 0) {
      results[j].min_slack = slack;
      results[j].witness = c.x;
    }
    if (index >= 0) worst[j].push_back({slack, index});
  };
  for (int i = 0; i < n_random; ++i) {
    Vec x;
    if (i % 2 == 0) {
      x = RandomInAnnulus(rng, n, lo, hi);
    } else {
      x = radii[(i / 2) % 4] * RandomUnit(rng, n);
    }
    const auto [e, q] = sample_noise(i);
    contexts.push_back(make_context(x, e, q));
    for (size_t j = 0; j < rows.size(); ++j) record(j, contexts.back(), i);
  }
  // Adversarial: per row, a local random search from its worst states (budget n_adv in total).
  const int per_row = rows.empty() ? 0 : n_adv / static_cast<int>(rows.size());
  for (size_t j = 0; j < rows.size(); ++j) {
    auto& w = worst[j];
    std::sort(w.begin(), w.end());
    const int starts = std::min<int>(3, static_cast<int>(w.size()));
    if (starts == 0) continue;
    const int iters = per_row / starts;
    for (int s = 0; s < starts; ++s) {
      const Context& base = contexts[w[s].second];
      Vec x = base.x;
      double best = w[s].first;
      double scale = 0.05 * x.norm();
      for (int it = 0; it < iters; ++it) {
        Vec trial = x + scale * RandomUnit(rng, n);
        const double norm = trial.norm();
        if (norm <= lo) trial *= 1.001 * lo / norm;
        if (norm > hi) trial *= hi / norm;
        const Context c = make_context(trial, base.e, base.q);
        const auto v = rows[j].eval(c);
        record(j, c, -1);
        if (v && std::isfinite(v->first) && std::isfinite(v->second) && v->second - v->first < best) {
          best = v->second - v->first;
          x = trial;
          scale *= 1.5;
        } else {
          scale *= 0.8;
        }
      }
    }
  }

  // ---- Formula rows (configuration level). ----
  LemmaCheckReport report;
  for (size_t j = 0; j < rows.size(); ++j) {
    results[j].name = rows[j].name;
    results[j].version = rows[j].version;
    results[j].inequality = rows[j].inequality;
    SetStatus(results[j], rows[j].hypotheses);
    report.checks.push_back(results[j]);
  }
  // A formula evaluated once: slack >= 0 holds; NaN is a violation.
  const auto formula = [&](std::string name, std::string inequality, double slack, const Hypotheses& hyp) {
    CheckResult f;
    f.name = std::move(name);
    f.version = "paper";
    f.inequality = std::move(inequality);
    f.samples = 1;
    f.min_slack = slack;
    f.non_finite = std::isfinite(slack) ? 0 : 1;
    f.violations = slack >= 0 && std::isfinite(slack) ? 0 : 1;
    SetStatus(f, hyp);
    report.checks.push_back(f);
  };
  // With wbar <= 0 both formulas change sign and would "hold": they need wbar > 0.
  const Hypotheses formula_hyp = decay + Hypotheses().Finite({{"LipL", LipL}, {"Lipf", Lipf}, {"Mtilde", Mt}});
  if (opt.method == Method::kObc)
    formula("OBC combined qbar", "(wbar/(delta LipL)) (delta/8 - (1 + delta Lipf)/16) >= 0 (E12: wrong, negative)",
            SeedCombinedQbar(wbar, LipL, Lipf, delta), formula_hyp);
  if (opt.method == Method::kDia) {
    const DiaFeasibility f = DiaRemark1(k, r, true);
    formula("DiA Remark 1 feasibility", "Remark 1 delta-bar root >= Thm 1's delta_min = 4 LipL r / wbar (P1: never)",
            f.root - f.delta_min, formula_hyp);
  }
  report.constants = k;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace fbv::verify

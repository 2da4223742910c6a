#include "bounds/table1.h"

#include <limits>
#include <stdexcept>

namespace fbv::bounds {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Interval containing +inf only ("no constraint"): [DBL_MAX, inf].
Interval Unbounded() { return Interval(std::numeric_limits<double>::max(), kInf, true); }

/// a / b for b >= 0: a/b when b > 0; "no constraint" when b = 0 and a > 0; empty otherwise.
Interval Div(const Interval& a, const Interval& b) {
  if (IsEmpty(a) || IsEmpty(b)) return Interval::empty();
  if (b.lower() > 0.0) return a / b;
  if (b.upper() == 0.0 && b.lower() == 0.0 && a.lower() > 0.0) return Unbounded();
  return Interval::empty();
}

Interval Min(const Interval& a, const Interval& b) {
  if (IsEmpty(a) || IsEmpty(b)) return Interval::empty();
  return Interval(std::min(a.lower(), b.lower()), std::min(a.upper(), b.upper()), true);
}

Interval I(double v) { return Interval(v); }

BoundEntry Row(std::string key, std::string label, std::optional<Interval> paper,
               std::optional<Interval> provable, std::vector<std::string> errata, std::string note,
               std::string kind = "upper-limit") {
  BoundEntry e;
  e.key = std::move(key);
  e.label = std::move(label);
  e.paper = paper;
  e.provable = provable;
  e.errata = std::move(errata);
  e.note = std::move(note);
  e.kind = std::move(kind);
  return e;
}

MethodTable Obc(const Table1Inputs& in) {
  const Interval d = in.delta, w = in.wbar, LL = in.LipL, Lf = in.Lipf, M = in.Mtilde;
  MethodTable t;
  t.method = Method::kObc;
  t.beta = 0.375;
  const Interval two_dLf = I(2.0) + d * Lf, one_dLf = I(1.0) + d * Lf;
  t.rows.push_back(Row("ebar", "ME only: ebar <= delta wbar / (4 LipL (c + delta Lipf)); paper c = 1, provable c = 2",
                       Div(d * w, I(4.0) * LL * one_dLf), Div(d * w, I(4.0) * LL * two_dLf),
                       {"E11"}, "one disturbance at a time, Euler point (add E9 for the true flow)"));
  t.rows.push_back(Row("qbar", "SD only: qbar <= wbar / (4 LipL)", Div(w, I(4.0) * LL),
                       Div(w, I(4.0) * LL), {"E11", "E13"},
                       "one disturbance at a time, Euler point; not simultaneously with ebar (E13)"));
  const Interval ebar_c = Div(d * w, I(24.0) * LL * two_dLf);
  const Interval qbar_c = Div(w, I(24.0) * LL);
  const Interval paper_qc = Div(w, d * LL) * (d / I(8.0) - one_dLf / I(16.0));
  t.rows.push_back(Row("ebar_combined", "combined ME+SD: ebar (paper: delta wbar/(16 LipL); provable: delta wbar/(24 LipL (2 + delta Lipf)))",
                       Div(d * w, I(16.0) * LL), ebar_c, {"E11", "E12"},
                       "provable: thirds of delta wbar / 8 in the combined condition of docs/theory.md 3.3"));
  t.rows.push_back(Row("qbar_combined", "combined ME+SD: qbar (paper: (wbar/(delta LipL))(delta/8 - (1+delta Lipf)/16); provable: wbar/(24 LipL))",
                       paper_qc, qbar_c, {"E12"},
                       "the paper's formula is dimensionally inconsistent and negative in E1-E5"));
  const Interval Mq = M + qbar_c;
  const Interval delta_c = Div(w, I(12.0) * LL * Lf * Mq);
  t.rows.push_back(Row("delta_combined", "combined condition: delta <= wbar / (12 LipL Lipf (Mtilde + qbar))",
                       std::nullopt, delta_c, {"E9"}, "true-flow term Lip_L Lip_f (Mtilde+qbar) delta^2 / 2"));
  t.rows.push_back(Row("delta_euler", "Euler vs flow (nominal): delta <= wbar / (2 LipL Lipf Mtilde)",
                       std::nullopt, Div(w, I(2.0) * LL * Lf * M), {"E9"},
                       "keeps -delta wbar/4 from -delta wbar/2 in the nominal case"));
  t.rows.push_back(Row("chi", "chi <= delta wbar / (c LipL ...): paper 8 LipL, provable 4 LipL (2 + delta Lipf)",
                       Div(d * w, I(8.0) * LL), Div(d * w, I(4.0) * LL * two_dLf), {"E8a"}, ""));
  const Interval delta_H3 = Div(in.lhat, I(4.0) * LL * Mq);
  const Interval delta_H4 = Div(in.ehat + in.qhat, Mq);
  t.rows.push_back(Row("delta_H3", "stay-in (H3): delta <= lhat / (4 LipL (Mtilde + qbar))", std::nullopt,
                       delta_H3, {"E3"}, "qbar = the combined qbar"));
  t.rows.push_back(Row("delta_H4", "inter-sample margin (H4): delta <= (ehat + qhat) / (Mtilde + qbar)",
                       std::nullopt, delta_H4, {"E3", "E10"}, "sufficient form of delta (Mtilde+qbar) <= s - alpha1^-1(lhat/2)"));
  t.rows.push_back(Row("NT", "reaching steps N_T = (Lhatstar - lhat/2) / (beta delta wbar); paper beta = 1/2, provable 3/8",
                       Div(in.Lhatstar - in.lhat / I(2.0), I(0.5) * d * w),
                       Div(in.Lhatstar - in.lhat / I(2.0), I(0.375) * d * w), {"E2"},
                       "a number of steps; the time is delta ceil(N_T)", "value"));
  t.ebar_certified = ebar_c;
  t.qbar_certified = qbar_c;
  t.delta_limit = Min(Min(delta_c, delta_H3), delta_H4);
  return t;
}

MethodTable Dia(const Table1Inputs& in) {
  const Interval d = in.delta, w = in.wbar, LL = in.LipL, Lf = in.Lipf, M = in.Mtilde, r = in.r;
  MethodTable t;
  t.method = Method::kDia;
  t.beta = 0.25;
  const Interval two_dLf = I(2.0) + d * Lf;
  t.rows.push_back(Row("r", "Theorem 1: r <= delta wbar / (4 LipL)", Div(d * w, I(4.0) * LL), std::nullopt,
                       {"E4", "P1"}, "no certified (r, delta): Remark 1 and Theorem 1 are jointly infeasible (P1)"));
  const Interval delta_min = Div(I(4.0) * LL * r, w);
  t.rows.push_back(Row("delta_min", "from the proof of Theorem 1: delta >= 4 LipL r / wbar", delta_min,
                       std::nullopt, {"E4"}, "missing from the theorem statement", "lower-limit"));
  // Remark 1 with the choices of docs/theory.md 3.2 [C].
  const Interval c = w / I(2.0);
  const Interval Mm = M + Div(c, I(2.0) * LL);
  const Interval T1 = Div(I(4.0) * r * LL, c);
  const Interval a1_paper = Square(Mm) * LL, a1 = Square(Mm) * Lf;
  const Interval a2 = Mm * (Mm + r * Lf);
  const Interval a3 = Div(c * r, I(4.0) * LL);
  const auto root = [&](const Interval& A1) {
    if (!(A1.lower() > 0.0)) return Div(a3, a2);  // a1 = 0: the linear root a3 / a2
    return (sqrt(Square(a2) + I(4.0) * A1 * a3) - a2) / (I(2.0) * A1);
  };
  const Interval eps3 = Min(in.s, in.ehat + in.qhat);
  const Interval stay = Div(in.lhat / I(4.0), LL * Mm);
  const Interval delta_bar = Min(Min(T1, stay), Min(Div(eps3, Mm), root(a1_paper)));
  t.rows.push_back(Row("delta", "Remark 1: delta_bar = min{T1, (l2 - l1)/(LipL M), eps3/M, quadratic root}",
                       delta_bar, std::nullopt, {"E5", "P1", "P2"},
                       "paper a1 = M^2 LipL; with a1 = M^2 Lipf (E5) the root is " +
                           std::to_string(root(a1).upper()) + "; T1 = 4 r LipL / c (P2)"));
  const Interval rbar = Min(Min(Div(in.lhat / I(4.0), LL), eps3), Min(in.sstar / I(2.0), Div(c, Lf * LL)));
  t.rows.push_back(Row("rbar", "Remark 1: rbar = min{eps2/LipL, eps3, eps4, c/(Lipf LipL)}", rbar, std::nullopt,
                       {"P1"}, "eps2 = lhat/4, eps3 = min(s, ehat+qhat), eps4 = sstar/2, c = wbar/2 [C]"));
  t.rows.push_back(Row("ebar", "ME/SD coupling: ebar <= delta wbar/(4 LipL (2 + delta Lipf)) - delta qbar/(2 + delta Lipf), qbar = 0",
                       Div(d * w, I(4.0) * LL * two_dLf), std::nullopt, {"E7", "P1"},
                       "algebra correct; only meaningful on top of a valid nominal DiA certificate (P1); x-target radius s + ebar"));
  t.rows.push_back(Row("qbar", "ME/SD coupling with ebar = 0: qbar <= wbar / (4 LipL)", Div(w, I(4.0) * LL),
                       std::nullopt, {"E7", "P1"}, "requires qbar < wbar / (4 LipL)"));
  // V_r certificate (docs/theory.md 3.2, corrected DiA), nominal (qbar = 0), nu = wbar / 2 [C].
  const Interval gamma = Div(w, LL) - Lf * r;
  const Interval eE = Lf * M * Square(d) / I(2.0);
  const Interval disc = Square(r) - I(2.0) * d * r * gamma + I(2.0) * r * eE + Square(d * M + eE);
  const Interval rho = disc.lower() >= 0.0 ? r - sqrt(disc) : Interval::empty();
  const Interval beta_dia = Div(rho * (w - w / I(2.0)), d * w * M);
  t.rows.push_back(Row("Vr_r", "V_r certificate: r <= lhat / (8 LipL) (offset)", std::nullopt,
                       Div(in.lhat, I(8.0) * LL), {"P1", "E6", "E6b"}, "V_r(x) = min over B_r(x) of L"));
  t.rows.push_back(Row("Vr_gamma", "V_r certificate: gamma = wbar/LipL - Lipf r (must be > 0)", std::nullopt, gamma,
                       {"E6c"}, "", "value"));
  t.rows.push_back(Row("Vr_rho", "V_r certificate: rho = r - sqrt(r^2 - 2 delta r gamma + 2 r e_E + (delta Mtilde + e_E)^2) (must be > 0)",
                       std::nullopt, rho, {"E6b"}, "empty when the square root is not real", "value"));
  t.rows.push_back(Row("Vr_beta", "V_r certificate: beta_DiA = rho (wbar - nu) / (delta wbar Mtilde), nu = wbar/2",
                       std::nullopt, beta_dia, {"E6b"},
                       "conditional on Assumption 2 at the aiming points (nu < wbar, mu >= rho / Mtilde), not checked here",
                       "value"));
  t.status = "no certified (r, delta): Remark 1 gives delta_bar <= " + std::to_string(delta_bar.upper()) +
             " but Theorem 1 needs delta >= " + std::to_string(delta_min.lower()) + " (P1)";
  return t;
}

MethodTable Infc(const Table1Inputs& in) {
  const Interval d = in.delta, w = in.wbar, LL = in.LipL, Lf = in.Lipf, M = in.Mtilde, a = in.alpha;
  MethodTable t;
  t.method = Method::kInfc;
  t.beta = 0.375;
  const Interval Z = LL;  // Z = min{LipL, sqrt(2 Lhatstar_e)/alpha} <= LipL: LipL is a valid bound
  const Interval I1 = Div(d * w, I(8.0) * (I(2.0) * LL + Z * d * Lf));
  const Interval I4 = Div(w, I(8.0) * Z);
  const Interval Mq = M + I4;
  t.rows.push_back(Row("ebar", "paper: delta wbar / (16 LipL); provable I1: delta wbar / (8 (2 LipL + Z delta Lipf))",
                       Div(d * w, I(16.0) * LL), I1, {}, "Z = LipL"));
  t.rows.push_back(Row("qbar", "paper: c1 wbar alpha + c2 Lipf (c1, c2 undefined); provable I4: wbar / (8 Z)",
                       std::nullopt, I4, {"E14"}, "the seed's constants are not defined anywhere available"));
  t.rows.push_back(Row("alpha_I2", "I2: alpha <= sqrt(wbar / (8 Lipf)) / LipL", std::nullopt,
                       Lf.upper() == 0.0 ? Unbounded() : Div(sqrt(Div(w, I(8.0) * Lf)), LL), {"E15"}, "D = alpha^2 LipL"));
  t.rows.push_back(Row("alpha_offset", "Lemma-1 offset alpha^2 LipL^2 / 2 <= lhat / 8: alpha <= sqrt(lhat / 4) / LipL",
                       std::nullopt, Div(sqrt(in.lhat / I(4.0)), LL), {"E3"}, ""));
  const Interval I3 = Div(w, I(4.0) * Z * Lf * Mq);
  const Interval I5 = Square(a) * w / (I(4.0) * Square(Mq));
  t.rows.push_back(Row("delta_I3", "I3: delta <= wbar / (4 Z Lipf (Mtilde + qbar))", std::nullopt, I3, {}, ""));
  t.rows.push_back(Row("delta_I5", "I5: delta <= alpha^2 wbar / (4 (Mtilde + qbar)^2)", std::nullopt, I5, {"E15"}, ""));
  const Interval delta_H3 = Div(in.lhat, I(4.0) * LL * Mq);
  const Interval delta_H4 = Div(in.ehat + in.qhat, Mq);
  t.rows.push_back(Row("delta_H3", "stay-in (H3): delta <= lhat / (4 LipL (Mtilde + qbar))", std::nullopt,
                       delta_H3, {"E3"}, ""));
  t.rows.push_back(Row("delta_H4", "inter-sample margin (H4): delta <= (ehat + qhat) / (Mtilde + qbar)",
                       std::nullopt, delta_H4, {"E3", "E10"}, ""));
  t.rows.push_back(Row("NT", "reaching steps N_T = (Lhatstar - lhat/2) / (beta delta wbar), beta = 3/8",
                       std::nullopt, Div(in.Lhatstar - in.lhat / I(2.0), I(0.375) * d * w), {"E2"}, "", "value"));
  t.ebar_certified = I1;
  t.qbar_certified = I4;
  t.delta_limit = Min(Min(I3, I5), Min(delta_H3, delta_H4));
  return t;
}

}  // namespace

const BoundEntry* MethodTable::Find(const std::string& key) const {
  for (const BoundEntry& e : rows)
    if (e.key == key) return &e;
  return nullptr;
}

const std::vector<Erratum>& Errata() {
  static const std::vector<Erratum> kErrata = {
      {"E1", "definition of wbar (Lemma 1)", "wbar := inf over sstar/2 <= |x| <= Rc of w(x)"},
      {"E2", "Thm 1 Step 3", "N_T = (Lhatstar - lhat/2)/(beta delta wbar) is a step count; time delta ceil(N_T)"},
      {"E3", "Lemma 1", "stay-in conditions (H1)-(H4) added"},
      {"E4", "Thm 1 statement", "add delta >= 4 LipL r / wbar"},
      {"P1", "Remark 1 + Thm 1", "jointly infeasible for every system: report no certified (r, delta); use V_r"},
      {"E5", "Remark 1, a1 := M^2 LipL", "dimensionally inconsistent; a1 := M^2 Lipf"},
      {"P2", "Remark 1, T1", "the implicit condition is equivalent to T1 <= 4 r LipL / c"},
      {"E6", "Thm 1 Step 2", "L(x_{k+1}) - L(x_k) <= LipL r + L(z*_{k+1}) - L(z*_k)"},
      {"E6b", "Thm 1 Step 2", "needs Assumption-2-type uniformity at the aiming points; V_r certificate"},
      {"E6c", "Thm 1 Step 1", "radial-projection version"},
      {"E7", "Section IV-A coupling", "target radius s + ebar; Lipf on B_{Sstar+ebar}; kappa(xi(k delta))"},
      {"E8a", "Thm 2 proof, chi branch", "chi <= delta wbar / (4 LipL (2 + delta Lipf))"},
      {"E8b", "Thm 2 proof", "theta# in f(x,U): needs convex f(x,U)"},
      {"E8c", "Thm 2 proof", "delta <= mu(wbar/2) required"},
      {"E9", "Thm 2 / Lemma 3", "Euler point vs flow: add LipL Lipf (Mtilde+qbar) delta^2/2"},
      {"E10", "shat = s - ehat - qhat", "units; shat > 0 needed; (H4) is the real check"},
      {"E11", "Lemma 3 P1, P2", "ME coefficient (2 + delta Lipf) for the true state"},
      {"E12", "combined OBC qbar", "printed formula wrong; use the combined condition of docs/theory.md 3.3"},
      {"E13", "Table 1 OBC row", "bounds hold one at a time"},
      {"E14", "Remark 2", "c1, c2 undefined; implement I4"},
      {"E15", "Section III-C", "L_alpha, alpha has units"},
      {"E16", "Notation", "B_R(x) := {z : |z - x| <= R}"},
      {"E17", "Section V", "Ltilde(phi) = min_lambda Ftilde(phi; lambda)"},
      {"E18", "Section V text vs tables", "use the table grid"},
      {"E19", "Tables 3/4", "DiA / InfC ebar = 0 rows identical: flag"},
      {"E20", "Assumption 2", "use the 'meaning that' clause; mu > 0"},
  };
  return kErrata;
}

MethodTable CalcTable1(Method method, const Table1Inputs& in) {
  switch (method) {
    case Method::kDia: return Dia(in);
    case Method::kInfc: return Infc(in);
    case Method::kObc: break;
  }
  return Obc(in);
}

MethodTable CalcTable1(const std::string& method, const Table1Inputs& in) {
  if (const std::optional<Method> m = ParseMethod(method)) return CalcTable1(*m, in);
  throw std::invalid_argument("CalcTable1: unknown method '" + method + "' (expected obc, dia or infc)");
}

}  // namespace fbv::bounds

#pragma once
/// @file
/// The bodies of the fuzzers, shared by the libFuzzer harnesses (fuzz/expression_fuzzer.cc,
/// fuzz/problem_file_fuzzer.cc) and the in-process smoke test of the CI suite
/// (tests/clf/expression_fuzz_smoke_test.cc).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bounds/errors.h"
#include "bounds/interval.h"
#include "bounds/problem.h"
#include "clf/expression.h"
#include "clf/min_type_problem.h"
#include "clf/problem_file.h"

namespace fbv::fuzz {

/// Parses `text` as one expression over x1, x2, u, lam with parameter a. A bad expression must
/// raise bounds::InputError with a location (anything else escapes and is a finding). A good one
/// is compiled and evaluated over double, Interval and FastInterval at a point and over a box;
/// the enclosures at the point and over the box must intersect, and Interval and FastInterval
/// must agree. Returns true if the text was accepted.
inline bool FuzzOneExpression(std::string_view text) {
  clf::ExpressionCompiler c;
  const clf::SourceLocation where{"fuzz", 1, 1};
  for (const char* name : {"x1", "x2", "u", "lam"}) c.DeclareInput(name, where);
  clf::Constant a;
  clf::ParseDecimal("0.5", &a);
  c.DefineConstant("a", a, where);
  clf::ExpressionCompiler::NodeId node = 0;
  try {
    node = c.Parse(text, where);
  } catch (const bounds::InputError& e) {
    if (e.line() < 1 || e.col() < 1 || e.col() > static_cast<int>(text.size()) + 1) {
      std::fprintf(stderr, "bad error location %d:%d for: %s\n", e.line(), e.col(), e.what());
      std::abort();
    }
    return false;
  }
  const clf::Program p = c.Compile({node});
  const std::vector<double> x{0.3, -1.25, 0.75, 2.0};
  const std::vector<double> vd = p.Eval(x);
  std::vector<bounds::Interval> xi, box;
  for (double v : x) {
    xi.emplace_back(v);
    box.emplace_back(v - 0.125, v + 0.25);
  }
  const bounds::Interval at_point = p.Eval(xi)[0];
  const bounds::Interval over_box = p.Eval(box)[0];
  if (bounds::IsFinite(at_point) && bounds::IsFinite(over_box) &&
      (at_point.upper() < over_box.lower() || over_box.upper() < at_point.lower())) {
    std::fprintf(stderr, "point enclosure [%a, %a] misses box enclosure [%a, %a]\n",
                 at_point.lower(), at_point.upper(), over_box.lower(), over_box.upper());
    std::abort();
  }
  bounds::Interval fast_result;
  {
    bounds::UpwardScope upward;
    std::vector<bounds::FastInterval> xf;
    for (const bounds::Interval& v : box) xf.push_back(bounds::ToFast(v));
    fast_result = bounds::ToInterval(p.Eval(xf)[0]);
  }
  if (bounds::IsFinite(fast_result) != bounds::IsFinite(over_box) ||
      (bounds::IsFinite(over_box) && (fast_result.lower() != over_box.lower() ||
                                      fast_result.upper() != over_box.upper()))) {
    std::fprintf(stderr, "FastInterval [%a, %a] differs from Interval [%a, %a]\n",
                 fast_result.lower(), fast_result.upper(), over_box.lower(), over_box.upper());
    std::abort();
  }
  (void)vd;
  return true;
}


namespace fuzz_detail {

[[noreturn]] inline void Finding(const char* what, double v, const bounds::Interval& box) {
  std::fprintf(stderr, "problem-file fuzzer: %s: double %a (%.17g) outside [%a, %a]\n", what, v, v,
               box.lower(), box.upper());
  std::abort();
}

/// True when the double v (an approximation computed in round-to-nearest) is consistent with the
/// rigorous enclosure e: both usable and v in e up to a relative slack for the rounding of the
/// double evaluation itself (glibc transcendentals, repeated squaring), or either unusable.
inline bool Consistent(double v, const bounds::Interval& e) {
  if (!std::isfinite(v) || !bounds::IsFinite(e)) return true;
  const double slack = 1e-9 * (1.0 + std::max({std::abs(v), std::abs(e.lower()), std::abs(e.upper())}));
  return e.lower() - slack <= v && v <= e.upper() + slack;
}

/// The harness refuses (returns without loading) a piecewise-affine mesh path that is not a plain
/// file name: a fuzzed absolute path could name /dev/zero or a FIFO and hang the run. Plain names
/// are looked up beside "fuzz.yaml", i.e. in the working directory (fuzz/run_fuzz.sh copies the
/// example meshes there).
inline bool MeshPathIsSafe(std::string_view text) {
  const std::size_t k = text.find("piecewise_affine");
  if (k == std::string_view::npos) return true;
  const std::string_view rest = text.substr(k);
  const std::size_t end = rest.find_first_of("\n}");
  const std::string_view line = rest.substr(0, end);
  return line.find('/') == std::string_view::npos && line.find('\\') == std::string_view::npos &&
         text.find("piecewise_affine", k + 1) == std::string_view::npos;
}

}  // namespace fuzz_detail

/// Loads `text` as a problem file named "fuzz.yaml". A bad file must raise bounds::InputError
/// (anything else escapes and is a finding). For an accepted file, at a state x inside the ball of
/// radius S and a small box around it (u: the centre of U):
///  - F(x, u) in double lies in the enclosure F(box, u);
///  - L(x) in double lies in EncloseL(box) (expression and piecewise-affine CLFs);
///  - for min-type CLFs, at every reported minimiser lambda* of L(x): G(x; lambda*) lies in
///    EncloseG(box, lambda*), grad_x G in EncloseGradXG, and the lower end of EncloseL(box) is
///    at most the upper end of EncloseG(box, lambda*) (L(x) <= G(x; lambda*));
/// a violation beyond rounding slack aborts. Returns true if the file was accepted.
inline bool FuzzOneProblemFile(std::string_view text) {
  using bounds::Interval;
  if (!fuzz_detail::MeshPathIsSafe(text)) return false;
  std::unique_ptr<bounds::Problem> p;
  try {
    p = clf::LoadProblemText(std::string(text), "fuzz.yaml");
  } catch (const bounds::InputError&) {
    return false;
  }
  const int n = p->n(), m = p->m();
  const double S = p->defaults().S;
  bounds::Vec x(n), u(m);
  bounds::IVec box(n), xpt(n), ubox(m);
  for (int i = 0; i < n; ++i) {
    x[i] = S * (0.375 - 0.25 * (i % 4)) / std::sqrt(static_cast<double>(n));
    const double h = 1e-3 * S;
    box[i] = Interval(x[i] - h, x[i] + h);
    xpt[i] = Interval(x[i]);
  }
  for (int j = 0; j < m; ++j) {
    const Interval& U = p->input_box()[j];
    u[j] = 0.5 * U.lower() + 0.5 * U.upper();
    ubox[j] = Interval(u[j]);
  }
  const bounds::Vec f = p->F(x, u);
  const bounds::IVec fb = p->F(box, ubox), fp = p->F(xpt, ubox);
  for (int i = 0; i < n; ++i) {
    if (!fuzz_detail::Consistent(f[i], fb[i])) fuzz_detail::Finding("F(x, u) vs F(box, u)", f[i], fb[i]);
    if (!fuzz_detail::Consistent(f[i], fp[i])) fuzz_detail::Finding("F(x, u) vs F([x], u)", f[i], fp[i]);
  }
  const Interval Lbox = p->EncloseL(box);
  if (const auto* mt = dynamic_cast<const clf::MinTypeProblem*>(p.get())) {
    const bounds::ClfPoint cp = mt->EvalL(x);
    for (double lam : cp.lambda_minimizers) {
      const double g = mt->EvalG(x, lam);
      const Interval gb = mt->EncloseG(box, Interval(lam));
      if (!fuzz_detail::Consistent(g, gb)) fuzz_detail::Finding("G(x; lambda*) vs EncloseG(box, lambda*)", g, gb);
      if (bounds::IsFinite(gb) && bounds::IsFinite(Lbox) && Lbox.lower() > gb.upper())
        fuzz_detail::Finding("EncloseL(box) above G(box; lambda*): lower end", Lbox.lower(), gb);
      const bounds::Vec dg = mt->EvalGradXG(x, lam);
      const bounds::IVec dgb = mt->EncloseGradXG(box, Interval(lam));
      for (int i = 0; i < n && i < dg.size() && i < dgb.size(); ++i)
        if (!fuzz_detail::Consistent(dg[i], dgb[i])) fuzz_detail::Finding("grad_x G vs EncloseGradXG", dg[i], dgb[i]);
    }
  } else {
    const double L = p->L(x);
    if (!fuzz_detail::Consistent(L, Lbox)) fuzz_detail::Finding("L(x) vs EncloseL(box)", L, Lbox);
  }
  return true;
}

}  // namespace fbv::fuzz

#pragma once
/// @file
/// The body of the expression fuzzer, shared by the libFuzzer harness (fuzz/expression_fuzzer.cc)
/// and the in-process smoke test of the CI suite (tests/clf/expression_fuzz_smoke_test.cc).

#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "bounds/errors.h"
#include "bounds/interval.h"
#include "clf/expression.h"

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

}  // namespace fbv::fuzz

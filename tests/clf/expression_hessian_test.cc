// Second-order evaluation of the expression language (clf::EncloseHessian, issue 15 item 1):
// exact Hessians of polynomials, containment of sampled exact Hessians for a transcendental
// expression, and refusal where the expression is not C^2.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "clf/expression.h"

namespace fbv::clf {
namespace {

using bounds::Interval;
using bounds::IVec;

Program Compile(const std::string& text, int n) {
  ExpressionCompiler c;
  const SourceLocation where{"test.yaml", 1, 1};
  for (int i = 1; i <= n; ++i) c.DeclareInput("x" + std::to_string(i), where);
  return c.Compile({c.Parse(text, where)});
}

IVec Box(std::initializer_list<std::pair<double, double>> sides) {
  IVec b(static_cast<int>(sides.size()));
  int i = 0;
  for (const auto& [lo, hi] : sides) b[i++] = Interval(lo, hi);
  return b;
}

TEST(ExpressionHessianTest, QuadraticFormIsExact) {
  const Program p = Compile("x1^2 + x1*x2 + 2*x2^2", 2);
  const auto H = EncloseHessian(p, Box({{-3, 2}, {0.5, 7}}));
  ASSERT_TRUE(H.has_value());
  const double exact[2][2] = {{2, 1}, {1, 4}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ((*H)(i, j).lower(), exact[i][j]);
      EXPECT_EQ((*H)(i, j).upper(), exact[i][j]);
    }
}

// L = sin(x1) x2 + exp(x1 x3) + x2^3: Hessian entries in closed form, sampled over the box.
TEST(ExpressionHessianTest, ContainsSampledHessians) {
  const Program p = Compile("sin(x1)*x2 + exp(x1*x3) + x2^3", 3);
  const IVec box = Box({{-0.5, 0.7}, {1.0, 1.5}, {-0.2, 0.3}});
  const auto H = EncloseHessian(p, box);
  ASSERT_TRUE(H.has_value());
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    double x[3];
    for (int i = 0; i < 3; ++i) x[i] = box[i].lower() + (box[i].upper() - box[i].lower()) * u01(gen);
    const double e = std::exp(x[0] * x[2]);
    const double h[3][3] = {{-std::sin(x[0]) * x[1] + x[2] * x[2] * e, std::cos(x[0]), e * (1 + x[0] * x[2])},
                            {std::cos(x[0]), 6 * x[1], 0.0},
                            {e * (1 + x[0] * x[2]), 0.0, x[0] * x[0] * e}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE((*H)(i, j).lower(), h[i][j] + 1e-12 * (1 + std::abs(h[i][j])));
        EXPECT_GE((*H)(i, j).upper(), h[i][j] - 1e-12 * (1 + std::abs(h[i][j])));
      }
  }
  // Symmetric enclosure, and not grossly wide on this small box.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ((*H)(i, j).lower(), (*H)(j, i).lower());
      EXPECT_LT(bounds::Width((*H)(i, j)), 10.0);
    }
}

TEST(ExpressionHessianTest, RefusesKinksAndSingularities) {
  EXPECT_FALSE(EncloseHessian(Compile("abs(x1) + x2^2", 2), Box({{1, 2}, {0, 1}})).has_value());
  EXPECT_FALSE(EncloseHessian(Compile("max(x1, x2)", 2), Box({{1, 2}, {0, 1}})).has_value());
  EXPECT_FALSE(EncloseHessian(Compile("sqrt(x1^2 + x2^2)", 2), Box({{-1, 1}, {-1, 1}})).has_value());
  EXPECT_THROW(EncloseHessian(Compile("x1 + x2", 2), Box({{0, 1}})), std::invalid_argument);
}

}  // namespace
}  // namespace fbv::clf

// The generated LQR problems (tests/test_utilities/linear_problems.h) as problem files: the YAML text
// loads (clf/problem_file.h) and gives the same f and L as the built-in class, and the Riccati
// solution has the residual the docs/theory.md 11.3 bound relies on.
#include <gtest/gtest.h>

#include <random>

#include "clf/problem_file.h"
#include "tests/test_utilities/linear_problems.h"

namespace fbv::clf {
namespace {

TEST(LinearProblemsTest, ProblemFileTextMatchesTheBuiltInClass) {
  std::mt19937_64 gen(3);
  std::normal_distribution<double> n01;
  for (const int n : {2, 3, 4, 6, 8}) {
    for (const testing::LinearQuadratic& q : {testing::IntegratorChain(n), testing::RandomLinear(n)}) {
      SCOPED_TRACE(q.name);
      const Eigen::MatrixXd E = q.A.transpose() * q.P + q.P * q.A - q.P * q.B * q.B.transpose() * q.P +
                                Eigen::MatrixXd::Identity(n, n);
      EXPECT_LT(E.norm(), 1e-6);
      const auto file = LoadProblemText(q.yaml, q.name + ".yaml");
      const testing::LinearQuadraticProblem built(q);
      ASSERT_EQ(file->n(), n);
      ASSERT_EQ(file->m(), built.m());
      EXPECT_TRUE(file->control_affine());
      for (int k = 0; k < 20; ++k) {
        bounds::Vec x(n), u(built.m());
        for (int i = 0; i < n; ++i) x[i] = q.S * n01(gen);
        for (int j = 0; j < built.m(); ++j) u[j] = std::tanh(n01(gen));
        EXPECT_LT((file->F(x, u) - built.F(x, u)).norm(), 1e-12 * (1 + built.F(x, u).norm()));
        EXPECT_NEAR(file->L(x), built.L(x), 1e-12 * (1 + built.L(x)));
      }
    }
  }
}

}  // namespace
}  // namespace fbv::clf

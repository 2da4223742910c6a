#include "clf/pwa_clf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <regex>

#include "bounds/errors.h"
#include "clf/problem_file.h"

namespace fbv::clf {
namespace {

using bounds::Interval;
using bounds::IVec;
using bounds::Vec;

const std::string kExamples = std::string(FBV_SOURCE_DIR) + "/examples/";

bool Contains(const Interval& x, double v) { return x.lower() <= v && v <= x.upper(); }

IVec Box(const Vec& lo, const Vec& hi) {
  IVec b(lo.size());
  for (int i = 0; i < lo.size(); ++i) b[i] = Interval(lo[i], hi[i]);
  return b;
}

/// |x|_1 at the vertices of the grid of [-h, h]^n with the given step.
PwaClf L1Grid(int n, double h, double step) {
  std::vector<Vec> v;
  std::vector<double> L;
  const int k = static_cast<int>(std::lround(h / step));
  std::vector<int> idx(n, -k);
  while (true) {
    Vec p(n);
    for (int i = 0; i < n; ++i) p[i] = idx[i] * step;
    v.push_back(p);
    L.push_back(p.lpNorm<1>());
    int d = 0;
    while (d < n && ++idx[d] > k) idx[d] = -k, ++d;
    if (d == n) break;
  }
  return PwaClf(std::move(v), std::move(L), "grid");
}

TEST(PwaClfTest, L1NormOnA2dGridIsExact) {
  const PwaClf L = L1Grid(2, 2.0, 0.5);
  EXPECT_EQ(L.dim(), 2);
  EXPECT_EQ(L.vertices().size(), 81u);
  EXPECT_EQ(L.simplices().size(), 128u);  // two triangles per grid square
  const Interval lip = L.LipschitzConstant();
  EXPECT_TRUE(Contains(lip, std::sqrt(2.0)));
  EXPECT_LT(bounds::Width(lip), 1e-15);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int k = 0; k < 2000; ++k) {
    const Vec x{{U(rng), U(rng)}};
    const bounds::ClfPoint p = L.Eval(x);
    EXPECT_NEAR(p.value, x.lpNorm<1>(), 1e-14);
    ASSERT_EQ(p.active_gradients.size(), 1u);
    EXPECT_EQ(p.active_gradients[0][0], x[0] > 0 ? 1.0 : -1.0);
    EXPECT_EQ(p.active_gradients[0][1], x[1] > 0 ? 1.0 : -1.0);
  }
}

TEST(PwaClfTest, KinksReportEveryActivePiece) {
  const PwaClf L = L1Grid(2, 2.0, 0.5);
  const bounds::ClfPoint axis = L.Eval(Vec{{0.0, 0.3}});
  EXPECT_EQ(axis.value, 0.3);
  EXPECT_EQ(axis.active_gradients.size(), 2u);  // (1, 1) and (-1, 1)
  const bounds::ClfPoint origin = L.Eval(Vec{{0.0, 0.0}});
  EXPECT_EQ(origin.value, 0.0);
  EXPECT_EQ(origin.active_gradients.size(), 4u);
  // Lower Dini derivative along theta: min over active pieces (here -|theta|_1 at the origin).
  const Vec theta{{0.6, -0.8}};
  double dmin = INFINITY;
  for (const Vec& g : origin.active_gradients) dmin = std::min(dmin, g.dot(theta));
  EXPECT_DOUBLE_EQ(dmin, -1.4);
}

TEST(PwaClfTest, BoxEnclosuresAreRigorousAndTight) {
  const PwaClf L = L1Grid(2, 2.0, 0.5);
  // Inside one quadrant the enclosure is exactly the range of x1 + x2.
  const Interval q = L.Enclose(Box(Vec{{0.1, 0.2}}, Vec{{0.3, 0.7}}));
  EXPECT_DOUBLE_EQ(q.lower(), 0.3);
  EXPECT_DOUBLE_EQ(q.upper(), 1.0);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> U(-1.9, 1.9), R(0.0, 0.4);
  for (int k = 0; k < 300; ++k) {
    const Vec c{{U(rng), U(rng)}};
    const Vec r{{R(rng), R(rng)}};
    const IVec box = Box((c - r).cwiseMax(-2.0), (c + r).cwiseMin(2.0));
    const Interval e = L.Enclose(box);
    ASSERT_TRUE(bounds::IsFinite(e));
    const auto grads = L.EncloseGradients(box);
    for (int s = 0; s < 50; ++s) {
      Vec x(2);
      for (int i = 0; i < 2; ++i)  // clamped: lo + w * 6/6 may round past the upper end
        x[i] = std::min(box[i].upper(), box[i].lower() + (box[i].upper() - box[i].lower()) * ((s + 3 * i) % 7) / 6.0);
      const bounds::ClfPoint p = L.Eval(x);
      // The double value carries rounding errors; the point enclosure holds the real L(x).
      EXPECT_GE(p.value, e.lower() - 1e-14);
      EXPECT_LE(p.value, e.upper() + 1e-14);
      const Interval at = L.Enclose(Box(x, x));
      EXPECT_TRUE(at.lower() <= e.upper() && e.lower() <= at.upper());
      for (const Vec& g : p.active_gradients) {
        bool found = false;
        for (const IVec& G : grads) found = found || (Contains(G[0], g[0]) && Contains(G[1], g[1]));
        EXPECT_TRUE(found);
      }
    }
    // Tight up to the pieces meeting the box: the true range is [min |x|_1, max |x|_1].
    EXPECT_GE(e.lower(), -1e-15);
  }
}

TEST(PwaClfTest, OutsideTheMeshNothingIsMadeUp) {
  const PwaClf L = L1Grid(2, 1.0, 0.5);
  EXPECT_TRUE(L.Contains(Vec{{1.0, -1.0}}));
  EXPECT_FALSE(L.Contains(Vec{{1.0, std::nextafter(-1.0, -2.0)}}));
  EXPECT_TRUE(std::isnan(L.Eval(Vec{{1.5, 0.0}}).value));
  EXPECT_TRUE(L.Eval(Vec{{1.5, 0.0}}).active_gradients.empty());
  const Interval e = L.Enclose(Box(Vec{{0.5, 0.5}}, Vec{{1.0, 1.0 + 1e-12}}));
  EXPECT_FALSE(bounds::IsFinite(e));
  const auto g = L.EncloseGradients(Box(Vec{{0.5, 0.5}}, Vec{{1.25, 0.75}}));
  ASSERT_EQ(g.size(), 1u);
  EXPECT_FALSE(bounds::IsFinite(g[0][0]));
  EXPECT_TRUE(bounds::IsFinite(L.Enclose(Box(Vec{{0.5, 0.5}}, Vec{{1.0, 1.0}}))));
  EXPECT_FALSE(L.ContainsBox(Box(Vec{{0.0, 0.0}}, Vec{{INFINITY, 0.0}})));
}

TEST(PwaClfTest, ScatteredDelaunayInterpolatesAQuadratic) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<Vec> v{Vec{{-1.5, -1.5}}, Vec{{1.5, -1.5}}, Vec{{1.5, 1.5}}, Vec{{-1.5, 1.5}}, Vec{{0.0, 0.0}}};
  for (int k = 0; k < 200; ++k) v.push_back(Vec{{U(rng), U(rng)}});
  std::vector<double> values;
  for (const Vec& p : v) values.push_back(p.squaredNorm());
  const PwaClf L(v, values, "scattered");
  // Interpolation: exact at vertices, and a convex function's interpolant lies above it.
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_NEAR(L.Eval(v[i]).value, values[i], 1e-14);
  double lip = 0.0;
  for (const PwaSimplex& s : L.simplices()) {
    // Independent check of each gradient: the affine piece reproduces all its vertex values.
    const Vec& v0 = v[s.vertices[0]];
    for (int k : s.vertices) EXPECT_NEAR(values[s.vertices[0]] + s.gradient_mid.dot(v[k] - v0), values[k], 1e-12);
    lip = std::max(lip, s.gradient_mid.norm());
  }
  EXPECT_TRUE(Contains(L.LipschitzConstant(), lip));
  for (int k = 0; k < 1000; ++k) {
    const Vec x{{1.4 * U(rng), 1.4 * U(rng)}};
    const double value = L.Eval(x).value;
    EXPECT_GE(value, x.squaredNorm() - 1e-12);
    const Interval at = L.Enclose(Box(x, x));
    EXPECT_TRUE(at.lower() <= value + 1e-14 && value - 1e-14 <= at.upper());
    EXPECT_LT(bounds::Width(at), 1e-13);
  }
}

TEST(PwaClfTest, ThreeDimensionalGrid) {
  const PwaClf L = L1Grid(3, 1.0, 0.5);
  EXPECT_EQ(L.dim(), 3);
  EXPECT_TRUE(Contains(L.LipschitzConstant(), std::sqrt(3.0)));
  EXPECT_LT(bounds::Width(L.LipschitzConstant()), 1e-15);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const Vec x{{U(rng), U(rng), U(rng)}};
    EXPECT_NEAR(L.Eval(x).value, x.lpNorm<1>(), 1e-14);
    const Vec lo = (x - Vec::Constant(3, 0.01)).cwiseMax(-1.0), hi = (x + Vec::Constant(3, 0.01)).cwiseMin(1.0);
    const Interval e = L.Enclose(Box(lo, hi));
    EXPECT_TRUE(Contains(e, x.lpNorm<1>()));
  }
  EXPECT_FALSE(bounds::IsFinite(L.Enclose(Box(Vec{{0.9, 0.0, 0.0}}, Vec{{1.1, 0.1, 0.1}}))));
}

void ExpectMeshError(const std::string& text, int line, int col, const std::string& pattern) {
  const std::string path = std::string(FBV_BINARY_DIR) + "/pwa_clf_test_mesh.txt";
  {
    std::ofstream out(path);
    out << text;
  }
  try {
    PwaClf::FromFile(path);
    ADD_FAILURE() << text;
  } catch (const bounds::InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.col(), col) << e.what();
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern))) << e.what();
  }
  std::remove(path.c_str());
}

TEST(PwaClfTest, BadMeshFiles) {
  ExpectMeshError("0 0 0\n", 1, 1, "expected 'dimension N'");
  ExpectMeshError("dimension 4\n", 1, 11, "dimension must be 2 or 3");
  ExpectMeshError("dimension 2\n0 0 0\n1 0\n", 3, 1, "expected 2 coordinates and a value, got 2");
  ExpectMeshError("dimension 2\n0 0 0\n1 x 1\n", 3, 3, "'x' is not a finite decimal");
  ExpectMeshError("dimension 2\n0 0 0\n1 0 1e999\n", 3, 5, "not a finite decimal");
  ExpectMeshError("dimension 2\n0 0 0\n1 0 1\n0 0 2\n", 4, 1, "repeats the vertex of line 2");
  ExpectMeshError("dimension 2\n0 0 0\n1 1 1\n2 2 2\n", 0, 0, "do not span R\\^2");
  ExpectMeshError("dimension 2 # nothing else\n", 1, 0, "needs at least 3 vertices");
}

TEST(PwaClfTest, MeshFilesMustBeUtf8AndSayThingsOnce) {
  // Issue 11: bytes that are not UTF-8 (in a comment too) and a repeated header are input errors.
  ExpectMeshError("# L = |x| \xB2\ndimension 2\n0 0 0\n1 0 1\n0 1 1\n", 1, 11, "byte 0xB2 is not valid UTF-8");
  ExpectMeshError("dimension 2\n0 0 0\n1 0\xA0" "1\n0 1 1\n", 3, 4, "byte 0xA0 is not valid UTF-8");
  ExpectMeshError("dimension 2\n0 0 0\n1 0 1\n0 1 1\n\xEF\xBF", 5, 1, "byte 0xEF");
  ExpectMeshError(std::string("dimension 2\n0 0 0\n1 0 1\n0 \0 1\n", 30), 4, 3, "NUL byte");
  ExpectMeshError("dimension 2\n0 0 0\ndimension 2\n1 0 1\n0 1 1\n", 3, 1, "expected 2 coordinates and a value");
  ExpectMeshError("dimension 2\n0 0 0\ndimension 2 2\n1 0 1\n0 1 1\n", 3, 1, "'dimension' is not a finite decimal");
  ExpectMeshError("dimension 2\n0 0 0\n1 0 --1\n0 1 1\n", 3, 5, "'--1' is not a finite decimal");
  ExpectMeshError("dimension 2.0\n", 1, 11, "dimension must be 2 or 3");
  ExpectMeshError("dimension 2\n0 0 0\n1 0 true\n0 1 1\n", 3, 5, "'true' is not a finite decimal");
}

TEST(PwaClfTest, ExampleProblemIsACompleteProblem) {
  // examples/pwa2d.yaml: x' = -x/2 + u, L = the interpolant of |x|^2 on the grid of step 1/4.
  const auto p = LoadProblemFile(kExamples + "pwa2d.yaml");
  EXPECT_EQ(p->n(), 2);
  EXPECT_TRUE(p->control_affine());
  EXPECT_EQ(p->InputMatrix(Vec::Zero(2)), bounds::Mat::Identity(2, 2));
  EXPECT_EQ(p->L(Vec{{0.25, -0.5}}), 0.3125);  // a vertex
  // Inside the cell [1/4, 1/2] x [-1/4, 0]: 0.0625 + 0.05 * 0.75 + 0.0625 * 0.8 (linear interpolation
  // of x1^2 and x2^2 along the cell edges; |x|^2 is separable, so both triangles agree).
  const Vec x{{0.3, -0.2}};
  EXPECT_NEAR(p->L(x), 0.15, 1e-15);
  const IVec cell = Box(Vec{{0.25, -0.5}}, Vec{{0.5, -0.25}});
  const Interval e = p->EncloseL(cell);
  EXPECT_NEAR(e.lower(), 0.125, 1e-15);
  EXPECT_NEAR(e.upper(), 0.5, 1e-15);
  // Decay along u = (-1, 1) at x: gradient (0.75, -0.25) on that cell, f = (-1.15, 1.1).
  IVec u(2);
  u << Interval(-1.0), Interval(1.0);
  const Interval d = p->EncloseDini(Box(x, x), u);
  EXPECT_TRUE(Contains(d, 0.75 * -1.15 - 0.25 * 1.1)) << d.lower() << " " << d.upper();
  EXPECT_LT(bounds::Width(d), 1e-12);
  const auto p3 = LoadProblemFile(kExamples + "pwa3d.yaml");
  EXPECT_DOUBLE_EQ(p3->L(Vec{{0.3, -0.2, 0.1}}), 0.6);
}

}  // namespace
}  // namespace fbv::clf

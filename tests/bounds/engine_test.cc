// The engine's policies (bounds/engine/policies.h): each bounding form, splitter and contractor
// on functions with known extrema (containment and the gap reached within a box budget),
// soundness against dense sampling for random polynomials on boxes, balls, annuli and bands,
// determinism with 1 and 2 threads, and the engine targets of issue 15 (enclosures, not times).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <random>
#include <vector>

#include "bounds/branch_and_bound.h"
#include "tests/bounds/engine_objectives.h"

namespace fbv::bounds {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One combination of policies.
struct Policy {
  BoundingForm form;
  Splitter splitter;
  int contractors;  // 0 none, 1 norm, 2 norm + monotonicity, 3 norm + monotonicity + bound
  std::string Name() const {
    return ToString(form) + "/" + ToString(splitter) + "/c" + std::to_string(contractors);
  }
};

std::vector<Policy> AllPolicies() {
  std::vector<Policy> out;
  for (BoundingForm form : {BoundingForm::kNatural, BoundingForm::kCentred, BoundingForm::kSecondOrder})
    for (Splitter s : {Splitter::kWidest, Splitter::kSmear})
      for (int c : {0, 1, 2, 3}) out.push_back({form, s, c});
  return out;
}

BnbOptions Options(const Policy& p, long max_boxes, double rel_tol) {
  BnbOptions o;
  o.rel_tol = rel_tol;
  o.abs_tol = 0.0;
  o.max_boxes = max_boxes;
  o.max_seconds = kInf;  // deterministic: boxes only
  o.form = p.form;
  o.splitter = p.splitter;
  if (p.contractors >= 1) o.contractors.push_back(NormContractor());
  if (p.contractors >= 2) o.contractors.push_back(MonotonicityContractor());
  if (p.contractors >= 3) o.contractors.push_back(BoundContractor());
  return o;
}

/// f(x) = x0 + sin(x1) on [0, 1] x [0, 3]: sup 2 at (1, pi/2), on a face of the box (where the
/// monotonicity contractor reduces every box), inf 0 at the origin.
Objective FaceMaximum() {
  Objective f;
  f.enclose = [](const IVec& x) { return x[0] + sin(x[1]); };
  f.gradient = [](const IVec& x) -> IVec { return IVec{{Interval(1.0), cos(x[1])}}; };
  f.hessian = [](const IVec& x) -> IMat {
    IMat H(2, 2);
    H << Interval(0.0), Interval(0.0), Interval(0.0), -sin(x[1]);
    return H;
  };
  return f;
}

struct Known {
  const char* name;
  Objective f;
  Region region;
  bool maximize;
  double exact;
  long boxes;  // budget within which every policy with a gradient reaches the gap
  double rel_tol;
};

std::vector<Known> KnownCases() {
  Mat P(2, 2);
  P << 1, 0.5, 0.5, 2;
  IVec box(2);
  box << Interval(0.0, 1.0), Interval(0.0, 3.0);
  IVec band_box(2);
  band_box << Interval(-2.0, 2.0), Interval(-2.0, 2.0);
  const Objective sq = test::GradientNormOfQuadratic(Mat::Identity(2, 2));
  LevelConstraint band{"norm band", [](const IVec& b) { return Square(b[0]) + Square(b[1]); }, 1.0, 2.0};
  Objective x0;
  x0.enclose = [](const IVec& b) { return b[0]; };
  x0.gradient = [](const IVec&) -> IVec { return IVec{{Interval(1.0), Interval(0.0)}}; };
  x0.hessian = [](const IVec&) -> IMat { return IMat::Constant(2, 2, Interval(0.0)); };
  return {
      {"E4 LipL", test::E4LipL(), Region::Ball(2, 1.0), true, 2.0, 200000, 1e-5},
      {"LipL of x1^2+x1x2+2x2^2", test::GradientNormOfQuadratic(P), Region::Ball(2, 1.0), true,
       2.0 * (1.5 + std::sqrt(0.5)), 20000, 1e-6},
      {"wbar x'=u", test::WbarIntegrator1D(), Region::Annulus(1, 0.1, 1.0), false, 0.2, 2000, 1e-6},
      {"wbar double integrator", test::WbarDoubleIntegrator(), Region::Annulus(2, 0.1, 1.0), false,
       test::WbarDoubleIntegratorInf(0.1), 100000, 1e-5},
      {"x0 + sin x1 on a box", FaceMaximum(), Region::Box(box), true, 2.0, 20000, 1e-6},
      {"x0 on a band", x0, Region::Box(band_box).With(band), true, std::sqrt(2.0), 100000, 1e-6},
  };
}

BnbResult RunKnown(const Known& k, const BnbOptions& o) {
  return k.maximize ? Maximize(k.f, k.region, o) : Minimize(k.f, k.region, o);
}

TEST(EngineTest, EveryPolicyEnclosesKnownExtremaAndReachesTheGap) {
  for (const Known& k : KnownCases()) {
    for (const Policy& p : AllPolicies()) {
      const bool natural = p.form == BoundingForm::kNatural;
      // The natural form converges linearly where the extremum lies on a curved boundary: a
      // smaller budget, containment only.
      const BnbOptions o = Options(p, natural ? 5000 : k.boxes, k.rel_tol);
      const BnbResult r = RunKnown(k, o);
      SCOPED_TRACE(std::string(k.name) + " " + p.Name());
      std::printf("%-26s %-26s [%.12g, %.12g] %7ld boxes %s\n", k.name, p.Name().c_str(), r.enclosure.lower(),
                  r.enclosure.upper(), r.boxes_processed, ToString(r.stop).c_str());
      ASSERT_TRUE(r.finite());
      EXPECT_LE(r.enclosure.lower(), k.exact);
      EXPECT_GE(r.enclosure.upper(), k.exact);
      if (!natural || k.region.kind == Region::Kind::kBox && k.region.constraints.empty()) {
        EXPECT_EQ(r.stop, BnbStop::kConverged);
        EXPECT_LE(Width(r.enclosure), k.rel_tol * std::abs(k.exact) * (1 + 1e-12));
      }
      ASSERT_TRUE(r.witness.has_value());
      EXPECT_TRUE(k.region.CertainlyContains(*r.witness));
    }
  }
}

/// A random polynomial sum_t c_t prod_i x_i^{e_ti} of degree <= 3 with its natural enclosure,
/// gradient and Hessian (monomials differentiated exactly), and a double evaluation.
struct Polynomial {
  int d = 0;
  std::vector<double> c;
  std::vector<std::vector<int>> e;

  static Interval Monomial(const IVec& x, const std::vector<int>& e, int di = -1, int dj = -1, double* k = nullptr) {
    std::vector<int> p = e;
    double factor = 1.0;
    for (int idx : {di, dj}) {
      if (idx < 0) continue;
      if (p[idx] == 0) {
        *k = 0.0;
        return Interval(0.0);
      }
      factor *= p[idx];
      --p[idx];
    }
    if (k) *k = factor;
    Interval m(1.0);
    for (size_t i = 0; i < p.size(); ++i)
      if (p[i] > 0) m *= pow(x[static_cast<int>(i)], p[i]);
    return m;
  }
  Interval Enclose(const IVec& x, int di = -1, int dj = -1) const {
    Interval s(0.0);
    for (size_t t = 0; t < c.size(); ++t) {
      double k = 1.0;
      const Interval m = Monomial(x, e[t], di, dj, &k);
      if (k != 0.0) s += Interval(c[t]) * Interval(k) * m;
    }
    return s;
  }
  double Eval(const Vec& x) const {
    double s = 0.0;
    for (size_t t = 0; t < c.size(); ++t) {
      double m = c[t];
      for (int i = 0; i < d; ++i) m *= std::pow(x[i], e[t][i]);
      s += m;
    }
    return s;
  }
  Objective AsObjective() const {
    Objective f;
    const Polynomial p = *this;
    f.enclose = [p](const IVec& x) { return p.Enclose(x); };
    f.gradient = [p](const IVec& x) -> IVec {
      IVec g(p.d);
      for (int i = 0; i < p.d; ++i) g[i] = p.Enclose(x, i);
      return g;
    };
    f.hessian = [p](const IVec& x) -> IMat {
      IMat H(p.d, p.d);
      for (int i = 0; i < p.d; ++i)
        for (int j = 0; j < p.d; ++j) H(i, j) = p.Enclose(x, i, j);
      return H;
    };
    return f;
  }
  static Polynomial Random(int d, std::mt19937_64& gen) {
    Polynomial p;
    p.d = d;
    std::uniform_real_distribution<double> coef(-2.0, 2.0);
    std::uniform_int_distribution<int> deg(0, 3);
    for (int t = 0; t < 6; ++t) {
      std::vector<int> e(d, 0);
      int left = deg(gen);
      for (int i = 0; i < d && left > 0; ++i) {
        std::uniform_int_distribution<int> take(0, left);
        e[i] = take(gen);
        left -= e[i];
      }
      if (left > 0) e[d - 1] += left;
      p.e.push_back(e);
      p.c.push_back(coef(gen));
    }
    return p;
  }
};

/// Dense sampling of the region (rejection from its box; for balls and annuli the norm test in
/// double): the largest and smallest values found, lower and upper bounds of sup and inf.
std::pair<double, double> SampleExtrema(const Polynomial& p, const Region& r, const LevelConstraint* band,
                                        std::mt19937_64& gen) {
  double mx = -kInf, mn = kInf;
  const int d = p.d;
  std::vector<std::uniform_real_distribution<double>> u;
  for (int i = 0; i < d; ++i) u.emplace_back(r.box[i].lower(), r.box[i].upper());
  for (int s = 0; s < 30000; ++s) {
    Vec x(d);
    for (int i = 0; i < d; ++i) x[i] = u[i](gen);
    if (r.kind != Region::Kind::kBox) {
      const double q = x.head(r.ball_dims).norm();
      if (q > r.outer || (r.kind == Region::Kind::kAnnulus && q < r.inner)) continue;
    }
    if (band) {
      double h = 0.0;
      for (int i = 0; i < d; ++i) h += x[i] * x[i];
      if (h < band->lo || h > band->hi) continue;
    }
    const double v = p.Eval(x);
    mx = std::max(mx, v);
    mn = std::min(mn, v);
  }
  return {mx, mn};
}

TEST(EngineTest, EveryPolicyIsSoundOnRandomPolynomialsOverBoxesBallsAnnuliAndBands) {
  std::mt19937_64 gen(2026);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const int d = 2 + trial % 2;
    const Polynomial poly = Polynomial::Random(d, gen);
    const Objective f = poly.AsObjective();
    IVec box(d);
    for (int i = 0; i < d; ++i) {
      const double a = -1.5 + 2.0 * u01(gen);
      box[i] = Interval(a, a + 0.5 + u01(gen));
    }
    const double R = 0.6 + u01(gen);
    const LevelConstraint band{"norm band", [](const IVec& b) {
                                 Interval s(0.0);
                                 for (int i = 0; i < b.size(); ++i) s += Square(b[i]);
                                 return s;
                               },
                               0.3, 1.2};
    struct Shape {
      Region region;
      const LevelConstraint* band;
    };
    Region ball = Region::Ball(d, R), annulus = Region::Annulus(d, 0.4 * R, R);
    const std::vector<Shape> shapes = {{Region::Box(box), nullptr},
                                       {ball, nullptr},
                                       {annulus, nullptr},
                                       {Region::Box(box).With(band), &band},
                                       {Region::Ball(d, 1.3).With(band), &band}};
    for (const Shape& s : shapes) {
      const auto [mx, mn] = SampleExtrema(poly, s.region, s.band, gen);
      if (!(mx > -kInf)) continue;  // the sampler found no point of the region
      for (const Policy& p : AllPolicies()) {
        const BnbOptions o = Options(p, 300, 1e-9);
        const BnbResult sup = Maximize(f, s.region, o);
        const BnbResult inf = Minimize(f, s.region, o);
        SCOPED_TRACE("trial " + std::to_string(trial) + " " + p.Name());
        if (sup.stop == BnbStop::kEmptyRegion) continue;
        EXPECT_GE(sup.enclosure.upper(), mx - 1e-12 * (1 + std::abs(mx)));
        EXPECT_LE(inf.enclosure.lower(), mn + 1e-12 * (1 + std::abs(mn)));
        EXPECT_LE(sup.enclosure.lower(), sup.enclosure.upper());
        if (sup.witness) {
          EXPECT_TRUE(s.region.CertainlyContains(*sup.witness));
          EXPECT_LE(sup.enclosure.lower(), poly.Eval(*sup.witness) + 1e-12 * (1 + std::abs(mx)));
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 400);
}

TEST(EngineTest, NormContractorKeepsEveryPointOfTheAnnulus) {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-1.2, 1.2), w(0.0, 0.8);
  const Region annulus = Region::Annulus(3, 0.5, 1.0, {Interval(-1.0, 1.0)});
  const auto contractor = NormContractor();
  Objective f;
  f.enclose = [](const IVec& b) { return b[0]; };
  int shrunk = 0, dropped = 0;
  for (int t = 0; t < 3000; ++t) {
    IVec X(4);
    for (int i = 0; i < 3; ++i) {
      const double a = u(gen);
      X[i] = Interval(a, a + w(gen));
    }
    X[3] = Interval(-1.0, 1.0);
    IVec Y = X;
    const bool kept = contractor->Contract(Y, ContractContext{f, annulus, -kInf});
    for (int s = 0; s < 200; ++s) {
      Vec x(4);
      std::uniform_real_distribution<double> in0(X[0].lower(), X[0].upper()), in1(X[1].lower(), X[1].upper()),
          in2(X[2].lower(), X[2].upper());
      x << in0(gen), in1(gen), in2(gen), 0.0;
      const double r = x.head(3).norm();
      if (r < 0.5 || r > 1.0) continue;
      ASSERT_TRUE(kept) << "a box holding a point of the annulus was dropped";
      for (int i = 0; i < 3; ++i) ASSERT_TRUE(Y[i].lower() <= x[i] && x[i] <= Y[i].upper());
    }
    if (!kept) ++dropped;
    else if (Width(Y[0]) + Width(Y[1]) + Width(Y[2]) < Width(X[0]) + Width(X[1]) + Width(X[2])) ++shrunk;
  }
  EXPECT_GT(shrunk, 100);
  EXPECT_GT(dropped, 10);
}

// The monotonicity contractor reduces a box only to a face that holds a point at least as good as
// every point of the box and the region: on a ball it moves a norm coordinate only toward the
// origin, or outward when the moved box stays inside; on a band (opaque h) never.
TEST(EngineTest, MonotonicityReducesOnlyWhereTheFaceStaysInTheRegion) {
  Objective x0;
  x0.enclose = [](const IVec& b) { return b[0]; };
  x0.gradient = [](const IVec&) -> IVec { return IVec{{Interval(1.0), Interval(0.0)}}; };
  const auto mono = MonotonicityContractor();
  const Region ball = Region::Ball(2, 1.0);
  IVec X(2);
  X << Interval(0.5, 0.9), Interval(0.5, 0.9);  // x0 -> 0.9 would leave the ball at x1 = 0.9
  IVec Y = X;
  ASSERT_TRUE(mono->Contract(Y, ContractContext{x0, ball, -kInf}));
  EXPECT_EQ(Y[0].lower(), 0.5);  // not reduced
  X << Interval(0.1, 0.2), Interval(0.1, 0.2);  // the moved box stays inside: reduced to x0 = 0.2
  Y = X;
  ASSERT_TRUE(mono->Contract(Y, ContractContext{x0, ball, -kInf}));
  EXPECT_EQ(Y[0].lower(), 0.2);
  EXPECT_EQ(Y[0].upper(), 0.2);
  // Decreasing toward 0 inside the ball: -x0 on x0 in [0.5, 0.9] moves to x0 = 0.5.
  Objective negx0 = x0;
  negx0.gradient = [](const IVec&) -> IVec { return IVec{{Interval(-1.0), Interval(0.0)}}; };
  X << Interval(0.5, 0.9), Interval(0.5, 0.9);
  Y = X;
  ASSERT_TRUE(mono->Contract(Y, ContractContext{negx0, ball, -kInf}));
  EXPECT_EQ(Y[0].upper(), 0.5);
  // ... but not in an annulus whose inner sphere the moved box may cross.
  const Region annulus = Region::Annulus(2, 0.75, 1.0);
  Y = X;
  ASSERT_TRUE(mono->Contract(Y, ContractContext{negx0, annulus, -kInf}));
  EXPECT_EQ(Y[0].upper(), 0.9);
  // A region with a level constraint is never reduced.
  const Region band = Region::Box(X).With({"h", [](const IVec& b) { return b[0]; }, 0.0, 0.6});
  Y = X;
  ASSERT_TRUE(mono->Contract(Y, ContractContext{x0, band, -kInf}));
  EXPECT_EQ(Y[0].upper(), 0.9);
  EXPECT_EQ(Y[0].lower(), 0.5);
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

::testing::AssertionResult Identical(const BnbResult& a, const BnbResult& b) {
  if (!SameBits(a.enclosure.lower(), b.enclosure.lower()) || !SameBits(a.enclosure.upper(), b.enclosure.upper()))
    return ::testing::AssertionFailure() << "enclosures differ";
  if (a.boxes_processed != b.boxes_processed || a.max_queue != b.max_queue || a.stop != b.stop)
    return ::testing::AssertionFailure() << "counts differ";
  if (a.witness.has_value() != b.witness.has_value() || (a.witness && *a.witness != *b.witness))
    return ::testing::AssertionFailure() << "witnesses differ";
  return ::testing::AssertionSuccess();
}

TEST(EngineTest, EveryPolicyGivesTheSameResultWithOneAndTwoThreads) {
  const Objective f = test::WbarChain3();
  const Region region = Region::Annulus(3, 0.1, 1.0);
  for (const Policy& p : AllPolicies()) {
    BnbOptions o = Options(p, 2000, 0.0);
    o.parallel = false;
    const BnbResult serial = Minimize(f, region, o);
    EXPECT_EQ(serial.stop, BnbStop::kBoxBudget) << p.Name();
    o.parallel = true;
    o.parallel_min_round_seconds = 0.0;  // every round on the threads
    for (const int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      EXPECT_TRUE(Identical(Minimize(f, region, o), serial)) << p.Name() << " threads " << threads;
    }
    o.parallel_min_round_seconds = BnbOptions{}.parallel_min_round_seconds;  // chosen per round
    EXPECT_TRUE(Identical(Minimize(f, region, o), serial)) << p.Name();
  }
}

// Issue 15's engine targets (the enclosures; bench/engine_bench.cc measures the time).
// E4: LipL = sup over |x| <= 1 of |grad |x|^2| = 2 (docs/theory.md section 8) at 1e-6 relative in
// under 10^6 boxes: the second-order form converges quadratically where the centred form of the
// natural enclosure alone stalls on the circle of maximisers.
TEST(EngineTest, TargetE4LipLAtOneInAMillionUnderAMillionBoxes) {
  BnbOptions o = Options({BoundingForm::kSecondOrder, Splitter::kWidest, 0}, 1000000, 1e-6);
  o.contractors = {NormContractor(), BoundContractor()};
  const BnbResult r = Maximize(test::E4LipL(), Region::Ball(2, 1.0), o);
  std::printf("E4 LipL [%.17g, %.17g] %ld boxes\n", r.enclosure.lower(), r.enclosure.upper(), r.boxes_processed);
  EXPECT_EQ(r.stop, BnbStop::kConverged);
  EXPECT_LE(r.enclosure.lower(), 2.0);
  EXPECT_GE(r.enclosure.upper(), 2.0);
  EXPECT_LE(r.enclosure.upper(), 2.0 * (1 + 1e-6));
  EXPECT_LT(r.boxes_processed, 1000000);
}

// wbar's lower end within 1e-6 relative of the exact infimum on the 1-D and 2-D cases, given the
// mignitude form of w (tests/bounds/engine_objectives.h): x' = u with L = x^2 (inf 2 a on
// a <= |x| <= 1) and the double integrator with L = x1^2 + x1 x2 + 2 x2^2 (inf 7 a^2 / 17).
TEST(EngineTest, TargetWbarLowerEndWithinOneInAMillion) {
  {
    const BnbOptions o = Options({BoundingForm::kCentred, Splitter::kWidest, 0}, 100000, 1e-6);
    const BnbResult r = Minimize(test::WbarIntegrator1D(), Region::Annulus(1, 0.1, 1.0), o);
    EXPECT_LE(r.enclosure.lower(), 0.2);
    EXPECT_GE(r.enclosure.lower(), 0.2 * (1 - 1e-6));
  }
  for (const double a : {0.1, 0.01}) {
    const double exact = test::WbarDoubleIntegratorInf(a);
    const BnbOptions o = Options({BoundingForm::kCentred, Splitter::kSmear, 2}, 1000000, 1e-6);
    const BnbResult r = Minimize(test::WbarDoubleIntegrator(), Region::Annulus(2, a, 1.0), o);
    std::printf("wbar double integrator, inner %g: [%.17g, %.17g] %ld boxes (exact %.17g)\n", a,
                r.enclosure.lower(), r.enclosure.upper(), r.boxes_processed, exact);
    EXPECT_EQ(r.stop, BnbStop::kConverged);
    EXPECT_LE(r.enclosure.lower(), exact);
    EXPECT_GE(r.enclosure.upper(), exact);
    EXPECT_GE(r.enclosure.lower(), exact * (1 - 1e-6));
  }
}

// The default policies (centred form, widest side, no contractor) and mean_value = false give
// the closed engine's results bit for bit: the values below were printed (%a) by main's
// bounds/branch_and_bound.cc at commit 0440abf for the same searches.
TEST(EngineTest, DefaultPoliciesReproduceTheClosedEngineBitForBit) {
  Objective f;
  f.enclose = [](const IVec& b) {
    return sin(Interval(7.0) * b[0]) * cos(Interval(5.0) * b[1]) + b[2] * b[3] - Square(b[1]);
  };
  f.gradient = [](const IVec& b) -> IVec {
    IVec g(4);
    g[0] = Interval(7.0) * cos(Interval(7.0) * b[0]) * cos(Interval(5.0) * b[1]);
    g[1] = -Interval(5.0) * sin(Interval(7.0) * b[0]) * sin(Interval(5.0) * b[1]) - Interval(2.0) * b[1];
    g[2] = b[3];
    g[3] = b[2];
    return g;
  };
  BnbOptions o;
  o.rel_tol = 0.0;
  o.abs_tol = 0.0;
  o.max_boxes = 30000;
  o.max_seconds = kInf;
  struct Golden {
    bool mean_value;
    double sup_lo, sup_hi;
    long boxes, queue;
    double inf_lo, inf_hi;
  };
  const Golden golden[] = {
      {false, 0x1.fd9b7a598836bp+1, 0x1.fd9f1437cd405p+1, 30119, 5882, -0x1.61376c8370225p+2, -0x1.60519f4b8206cp+2},
      {true, 0x1.fd9cade767573p+1, 0x1.fd9ee7c45068fp+1, 30087, 3076, -0x1.61052868d6cc8p+2, -0x1.605f43b2c31c4p+2},
  };
  const Region region = Region::Annulus(3, 0.25, 2.0, {Interval(-1.0, 1.5)});
  for (const Golden& g : golden) {
    o.mean_value = g.mean_value;
    const BnbResult sup = Maximize(f, region, o), inf = Minimize(f, region, o);
    EXPECT_TRUE(SameBits(sup.enclosure.lower(), g.sup_lo)) << sup.enclosure.lower();
    EXPECT_TRUE(SameBits(sup.enclosure.upper(), g.sup_hi)) << sup.enclosure.upper();
    EXPECT_EQ(sup.boxes_processed, g.boxes);
    EXPECT_EQ(sup.max_queue, g.queue);
    EXPECT_TRUE(SameBits(inf.enclosure.lower(), g.inf_lo)) << inf.enclosure.lower();
    EXPECT_TRUE(SameBits(inf.enclosure.upper(), g.inf_hi)) << inf.enclosure.upper();
  }
}

// bounds/engine/ depends only on the interval scalar, the vector types of problem.h, progress.h and
// itself, in the order region <- objective <- policies <- options <- evaluate <- search (README.md).
TEST(EngineTest, EngineIncludesPointOneWay) {
  const std::filesystem::path dir = std::filesystem::path(FBV_SOURCE_DIR) / "bounds" / "engine";
  const std::map<std::string, int> rank = {{"region", 0}, {"objective", 0}, {"policies", 1},
                                           {"options", 2}, {"evaluate", 3},
                                           {"search", 4}};
  const std::set<std::string> outside = {"bounds/interval.h", "bounds/problem.h", "bounds/progress.h"};
  const std::regex include(R"re(#include "([^"]+)")re");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string stem = entry.path().stem().string();
    ASSERT_TRUE(rank.count(stem)) << "new engine file " << entry.path() << ": give it a rank here";
    std::ifstream in(entry.path());
    std::string line;
    ++files;
    while (std::getline(in, line)) {
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      const std::string target = m[1];
      if (outside.count(target)) continue;
      ASSERT_EQ(target.rfind("bounds/engine/", 0), 0u) << entry.path() << " includes " << target;
      const std::string tstem = std::filesystem::path(target).stem().string();
      ASSERT_TRUE(rank.count(tstem)) << target;
      if (tstem != stem) EXPECT_LT(rank.at(tstem), rank.at(stem)) << entry.path() << " includes " << target;
    }
  }
  EXPECT_GE(files, 9);
}

}  // namespace
}  // namespace fbv::bounds

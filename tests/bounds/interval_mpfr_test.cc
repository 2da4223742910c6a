// Random-box inclusion against MPFR (200 bits): for every primitive, kBoxes random boxes with 8
// points each (the corners, then random points inside); the enclosure computed by FastInterval
// inside an UpwardScope must contain the MPFR value of the function at every point, and Interval
// must give the same bits as FastInterval (checked on the first boxes of each primitive).
//
// Default: 100,000 boxes per primitive for + - * / min max sqr abs sqrt exp log sin cos tan atan tanh
// pown, 20,000 for sinh cosh asin acos asinh acosh atanh (about 30 s on one core). Longer run:
//   FBV_LONG_TESTS=1 ./interval_mpfr_test          (20x the boxes, ~10 min)
//   FBV_MPFR_BOXES=N ./interval_mpfr_test          (exactly N boxes per primitive)
// Seeds are fixed (per primitive), so a failure is reproducible; the first failures are printed.

#include <gtest/gtest.h>
#include <mpfr.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "bounds/interval.h"

namespace fbv::bounds {
namespace {

constexpr int kBits = 200;
constexpr int kPoints = 8;
constexpr double kPiD = 3.141592653589793;

int BoxesPerPrimitive() {
  if (const char* n = std::getenv("FBV_MPFR_BOXES")) return std::max(1, std::atoi(n));
  if (const char* l = std::getenv("FBV_LONG_TESTS"); l != nullptr && std::string(l) == "1") return 2000000;
  return 100000;
}

using Rng = std::mt19937_64;

double Uniform(Rng& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

/// Where the boxes of one argument are drawn from.
struct Domain {
  double lo, hi;        // the function's domain (closed)
  double min_mag = 0;   // smallest magnitude of a log-uniform end (0: none)
  bool avoid_zero = false;  // the box must not contain 0 (divisors, negative powers)
  bool near_half_pi = false;  // also draw boxes near multiples of pi/2
};

struct Box {
  double lo, hi;
};

Box RandomBox(Rng& rng, const Domain& d) {
  for (;;) {
    double a;
    const double r = Uniform(rng, 0.0, 1.0);
    const double max_mag = std::max(std::fabs(d.lo), std::fabs(d.hi));
    if (d.near_half_pi && r < 0.2) {
      const int k = std::uniform_int_distribution<int>(-2000, 2000)(rng);
      a = k * (kPiD / 2) + std::ldexp(Uniform(rng, -1.0, 1.0), -std::uniform_int_distribution<int>(0, 52)(rng));
    } else if (r < 0.6 && d.min_mag > 0) {
      a = std::exp(Uniform(rng, std::log(d.min_mag), std::log(max_mag)));
      if (d.lo < 0 && (d.hi <= 0 || Uniform(rng, 0.0, 1.0) < 0.5)) a = -a;
    } else {
      a = Uniform(rng, d.lo, d.hi);
    }
    a = std::clamp(a, d.lo, d.hi);
    double w = 0;
    const double s = Uniform(rng, 0.0, 1.0);
    if (s < 0.15) {
      w = 0;  // point box
    } else if (s < 0.85) {
      w = std::pow(10.0, Uniform(rng, -16.0, 0.5)) * std::max(std::fabs(a), 1e-3);
    } else {
      w = Uniform(rng, 0.0, std::min(d.hi - d.lo, 20.0));
    }
    Box b{a, std::min(a + w, d.hi)};
    if (Uniform(rng, 0.0, 1.0) < 0.5) b = Box{std::max(a - w, d.lo), a};
    if (d.avoid_zero && b.lo <= 0.0 && b.hi >= 0.0) continue;
    if (b.lo <= b.hi && std::isfinite(b.lo) && std::isfinite(b.hi)) return b;
  }
}

/// The k-th test point of a box: the ends first, then uniform points inside.
double PointOf(Rng& rng, const Box& b, int k, bool first_end_low) {
  if (k == 0) return first_end_low ? b.lo : b.hi;
  if (k == 1) return first_end_low ? b.hi : b.lo;
  return std::clamp(b.lo + Uniform(rng, 0.0, 1.0) * (b.hi - b.lo), b.lo, b.hi);
}

struct Primitive {
  std::string name;
  int arity;
  Domain dx, dy;
  std::function<FastInterval(const FastInterval&, const FastInterval&, int)> fast;
  std::function<Interval(const Interval&, const Interval&, int)> slow;
  std::function<void(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, int)> ref;
  std::pair<int, int> exponents{0, 0};  // for pown: n drawn uniformly from this range, n != 0
  double share = 1.0;  // fraction of the boxes (the functions beyond issue 2's list get fewer)
};

#define FBV_UNARY(NAME, FN, MPFR_FN, ...)                                                          \
  Primitive {                                                                                      \
    NAME, 1, Domain{__VA_ARGS__}, Domain{0, 0},                                                    \
        [](const FastInterval& x, const FastInterval&, int) { return FN(x); },                     \
        [](const Interval& x, const Interval&, int) { return FN(x); },                             \
        [](mpfr_ptr r, mpfr_srcptr x, mpfr_srcptr, int) { MPFR_FN(r, x, MPFR_RNDN); }              \
  }

#define FBV_BINARY(NAME, EXPR, MPFR_FN, DX, DY)                                                    \
  Primitive {                                                                                      \
    NAME, 2, DX, DY, [](const FastInterval& x, const FastInterval& y, int) { return EXPR; },       \
        [](const Interval& x, const Interval& y, int) { return EXPR; },                            \
        [](mpfr_ptr r, mpfr_srcptr x, mpfr_srcptr y, int) { MPFR_FN(r, x, y, MPFR_RNDN); }         \
  }

template <typename I>
I Sqr(const I& x) {
  return boost::numeric::square(x);
}
template <typename I>
I Abs(const I& x) {
  return boost::numeric::abs(x);
}
void MpfrSqr(mpfr_ptr r, mpfr_srcptr x, mpfr_rnd_t rnd) { mpfr_sqr(r, x, rnd); }
void MpfrAbs(mpfr_ptr r, mpfr_srcptr x, mpfr_rnd_t rnd) { mpfr_abs(r, x, rnd); }

std::vector<Primitive> Primitives() {
  using std::acos, std::acosh, std::asin, std::asinh, std::atan, std::atanh, std::cos, std::cosh, std::exp,
      std::log, std::sin, std::sinh, std::sqrt, std::tan, std::tanh;
  const Domain wide{-1e6, 1e6, 1e-10};
  const Domain divisor{-1e6, 1e6, 1e-6, true};
  std::vector<Primitive> p = {
      FBV_BINARY("add", x + y, mpfr_add, wide, wide),
      FBV_BINARY("sub", x - y, mpfr_sub, wide, wide),
      FBV_BINARY("mul", x * y, mpfr_mul, wide, wide),
      FBV_BINARY("div", x / y, mpfr_div, wide, divisor),
      FBV_BINARY("min", min(x, y), mpfr_min, wide, wide),
      FBV_BINARY("max", max(x, y), mpfr_max, wide, wide),
      FBV_UNARY("sqr", Sqr, MpfrSqr, -1e6, 1e6, 1e-10),
      FBV_UNARY("abs", Abs, MpfrAbs, -1e6, 1e6, 1e-10),
      FBV_UNARY("sqrt", sqrt, mpfr_sqrt, 0.0, 1e12, 1e-12),
      FBV_UNARY("exp", exp, mpfr_exp, -745.0, 709.0, 1e-12),
      FBV_UNARY("log", log, mpfr_log, 1e-300, 1e300, 1e-300),
      FBV_UNARY("sin", sin, mpfr_sin, -1e5, 1e5, 1e-10, false, true),
      FBV_UNARY("cos", cos, mpfr_cos, -1e5, 1e5, 1e-10, false, true),
      FBV_UNARY("tan", tan, mpfr_tan, -1e5, 1e5, 1e-10, false, true),
      FBV_UNARY("atan", atan, mpfr_atan, -1e8, 1e8, 1e-10),
      FBV_UNARY("tanh", tanh, mpfr_tanh, -30.0, 30.0, 1e-10),
      FBV_UNARY("sinh", sinh, mpfr_sinh, -709.0, 709.0, 1e-10),
      FBV_UNARY("cosh", cosh, mpfr_cosh, -709.0, 709.0, 1e-10),
      FBV_UNARY("asin", asin, mpfr_asin, -1.0, 1.0, 1e-10),
      FBV_UNARY("acos", acos, mpfr_acos, -1.0, 1.0, 1e-10),
      FBV_UNARY("asinh", asinh, mpfr_asinh, -1e8, 1e8, 1e-10),
      FBV_UNARY("acosh", acosh, mpfr_acosh, 1.0, 1e8, 1.0),
      FBV_UNARY("atanh", atanh, mpfr_atanh, -std::nextafter(1.0, 0.0), std::nextafter(1.0, 0.0), 1e-10),
  };
  Primitive pown{"pown",
                 1,
                 Domain{-10.0, 10.0, 1e-3, true},
                 Domain{0, 0},
                 [](const FastInterval& x, const FastInterval&, int n) { return pow(x, n); },
                 [](const Interval& x, const Interval&, int n) { return pow(x, n); },
                 [](mpfr_ptr r, mpfr_srcptr x, mpfr_srcptr, int n) { mpfr_pow_si(r, x, n, MPFR_RNDN); },
                 {-6, 9}};
  p.push_back(pown);
  Primitive pown_pos = pown;  // non-negative powers over boxes that may contain 0
  pown_pos.name = "pown+";
  pown_pos.dx = Domain{-10.0, 10.0, 1e-3};
  pown_pos.exponents = {1, 9};
  p.push_back(pown_pos);
  for (Primitive& q : p) {
    for (const char* extra : {"sinh", "cosh", "asin", "acos", "asinh", "acosh", "atanh"})
      if (q.name == extra) q.share = 0.2;
  }
  return p;
}

struct Sample {
  Box x, y;
  int n;
  double px[kPoints], py[kPoints];
  double lo, hi;
};

TEST(IntervalMpfrTest, RandomBoxesAreEnclosed) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const int all_boxes = BoxesPerPrimitive();
  std::printf("%d boxes x %d points per primitive (a fifth for sinh cosh asin acos asinh acosh atanh), MPFR at %d bits\n",
              all_boxes, kPoints, kBits);
  constexpr int kChunk = 4096;
  constexpr int kCompared = 5000;  // boxes per primitive where Interval and FastInterval are compared
  mpfr_t px, py, r;
  mpfr_inits2(kBits, px, py, r, static_cast<mpfr_ptr>(nullptr));
  int total_failures = 0;
  std::uint64_t seed = 1;
  for (const Primitive& prim : Primitives()) {
    Rng rng(seed++);
    const std::clock_t start = std::clock();
    const int boxes = std::max(1, static_cast<int>(all_boxes * prim.share));
    int failures = 0, empty = 0, unbounded = 0, mismatches = 0;
    std::vector<Sample> chunk(kChunk);
    for (int done = 0; done < boxes; done += kChunk) {
      const int count = std::min(kChunk, boxes - done);
      for (int i = 0; i < count; ++i) {
        Sample& s = chunk[i];
        s.x = RandomBox(rng, prim.dx);
        s.y = prim.arity == 2 ? RandomBox(rng, prim.dy) : Box{0, 0};
        s.n = 0;
        while (s.n == 0 && prim.exponents.second != 0)
          s.n = std::uniform_int_distribution<int>(prim.exponents.first, prim.exponents.second)(rng);
        const bool low_first = rng() & 1;
        for (int k = 0; k < kPoints; ++k) {
          s.px[k] = PointOf(rng, s.x, k, true);
          s.py[k] = PointOf(rng, s.y, k, low_first);
        }
      }
      {
        UpwardScope scope;
        for (int i = 0; i < count; ++i) {
          Sample& s = chunk[i];
          const FastInterval e = prim.fast(FastInterval(s.x.lo, s.x.hi, true), FastInterval(s.y.lo, s.y.hi, true), s.n);
          s.lo = e.lower();
          s.hi = e.upper();
        }
      }
      for (int i = 0; i < count; ++i) {
        const Sample& s = chunk[i];
        if (done + i < kCompared) {
          const Interval e = prim.slow(Interval(s.x.lo, s.x.hi, true), Interval(s.y.lo, s.y.hi, true), s.n);
          if (!(e.lower() == s.lo && e.upper() == s.hi) && !(std::isnan(e.lower()) && std::isnan(s.lo))) ++mismatches;
        }
        if (std::isnan(s.lo) || std::isnan(s.hi)) {
          ++empty;  // never empty on these domains: counted as a failure below
          if (failures++ < 5)
            std::printf("  %s: EMPTY for x=[%a, %a] y=[%a, %a] n=%d\n", prim.name.c_str(), s.x.lo, s.x.hi, s.y.lo,
                        s.y.hi, s.n);
          continue;
        }
        if (!std::isfinite(s.lo) || !std::isfinite(s.hi)) ++unbounded;
        for (int k = 0; k < kPoints; ++k) {
          mpfr_set_d(px, s.px[k], MPFR_RNDN);
          mpfr_set_d(py, s.py[k], MPFR_RNDN);
          prim.ref(r, px, py, s.n);
          const bool inside = !mpfr_nan_p(r) && mpfr_cmp_d(r, s.lo) >= 0 && mpfr_cmp_d(r, s.hi) <= 0;
          if (!inside) {
            if (failures++ < 5) {
              std::printf("  %s: FAIL x=[%a, %a] y=[%a, %a] n=%d at (%a, %a): ours [%a, %a], mpfr %.20g\n",
                          prim.name.c_str(), s.x.lo, s.x.hi, s.y.lo, s.y.hi, s.n, s.px[k], s.py[k], s.lo, s.hi,
                          mpfr_get_d(r, MPFR_RNDN));
            }
          }
        }
      }
    }
    std::printf("%-6s %8d boxes  %2d failures  %6d unbounded  %d empty  %d Interval/FastInterval mismatches  %.1f s\n",
                prim.name.c_str(), boxes, failures, unbounded, empty, mismatches,
                static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC);
    EXPECT_EQ(failures, 0) << prim.name;
    EXPECT_EQ(mismatches, 0) << prim.name;
    total_failures += failures;
  }
  mpfr_clears(px, py, r, static_cast<mpfr_ptr>(nullptr));
  EXPECT_EQ(total_failures, 0);
}

}  // namespace
}  // namespace fbv::bounds

#pragma once
/// @file
/// High-precision reference values with MPFR for tests (header-only; tests link MPFR).
///   fbv::test::Mpfr y(200);  mpfr_sin(y.get(), fbv::test::Mpfr(200, x).get(), MPFR_RNDN);
///   EXPECT_TRUE(y.InsideOf(lo, hi));
/// With 200 bits, a value wrongly judged inside would have to lie within 2^-200 relative of an end.

#include <mpfr.h>

#include <cmath>

namespace fbv::test {

/// RAII mpfr_t.
class Mpfr {
 public:
  explicit Mpfr(mpfr_prec_t bits) { mpfr_init2(v_, bits); }
  Mpfr(mpfr_prec_t bits, double x) {
    mpfr_init2(v_, bits);
    mpfr_set_d(v_, x, MPFR_RNDN);  // exact for bits >= 53
  }
  Mpfr(const Mpfr&) = delete;
  Mpfr& operator=(const Mpfr&) = delete;
  ~Mpfr() { mpfr_clear(v_); }
  mpfr_ptr get() { return v_; }
  mpfr_srcptr get() const { return v_; }
  /// lo <= value <= hi (false for NaN; ends may be infinite).
  bool InsideOf(double lo, double hi) const {
    if (mpfr_nan_p(v_) || std::isnan(lo) || std::isnan(hi)) return false;
    return mpfr_cmp_d(v_, lo) >= 0 && mpfr_cmp_d(v_, hi) <= 0;
  }
  double ToDouble() const { return mpfr_get_d(v_, MPFR_RNDN); }

 private:
  mpfr_t v_;
};

}  // namespace fbv::test

#include "bounds/interval.h"

#include <sstream>

namespace fbv::bounds {

Interval Exact(long long num, long long den) {
  // Volatile operands: the division must happen at run time, in upward mode.
  volatile double nv = static_cast<double>(num);
  volatile double dv = static_cast<double>(den);
  const double n = nv, d = dv;
  if (static_cast<long long>(n) != num || static_cast<long long>(d) != den) {
    // Not representable: enclose each operand first.
    const double nd = n, dd = d;
    Interval ni(std::nextafter(nd, -INFINITY), std::nextafter(nd, INFINITY));
    Interval di(std::nextafter(dd, -INFINITY), std::nextafter(dd, INFINITY));
    return ni / di;
  }
  return Interval(n) / Interval(d);
}

Interval Pi() { return boost::numeric::interval_lib::pi<Interval>(); }

namespace {
bool StrictlyContains(const Interval& x, double below, double above) {
  return x.lower() <= below && above <= x.upper();
}
}  // namespace

std::string RoundingSelfTest() {
  std::ostringstream err;
  err.precision(17);
  // 1/3 from literals and from run-time operands: must have width > 0.
  const Interval third_lit = Interval(1.0) / Interval(3.0);
  volatile double one_v = 1.0, three_v = 3.0;
  const double one = one_v, three = three_v;
  const Interval third_rt = Interval(one) / Interval(three);
  for (const Interval& t : {third_lit, third_rt}) {
    if (!(t.lower() < t.upper()) || !(t.lower() * 3.0 <= 1.0)) {
      err << "1/3 enclosed by the point [" << t.lower() << ", " << t.upper() << "]";
      return err.str();
    }
  }
  // Sum of ten 0.1: the exact sum of ten copies of the double 0.1 is 1 + 5.55e-17; must be enclosed.
  Interval sum(0.0);
  for (int i = 0; i < 10; ++i) sum += Interval(0.1);
  if (!(sum.lower() < sum.upper()) || !(sum.upper() >= 1.0)) {
    err << "sum of ten 0.1 gave [" << sum.lower() << ", " << sum.upper() << "]";
    return err.str();
  }
  const Interval tenth = Exact(1, 10);
  if (!(tenth.lower() < tenth.upper()) || !StrictlyContains(tenth, tenth.lower(), tenth.upper())) {
    err << "Exact(1, 10) is a point";
    return err.str();
  }
  // sqrt of a literal (GCC folds sqrt(2.0) in round-to-nearest unless guarded).
  const Interval r2 = sqrt(Interval(2.0));
  if (!(r2.lower() < r2.upper()) || !(Square(Interval(r2.lower())).lower() <= 2.0) ||
      !(Square(Interval(r2.upper())).upper() >= 2.0)) {
    err << "sqrt(2) enclosed by [" << r2.lower() << ", " << r2.upper() << "]";
    return err.str();
  }
  // cos at the double nearest pi: true value -1 + 7.5e-33, so the upper end must exceed -1.
  const double pid = 3.141592653589793;
  const Interval c = cos(Interval(pid));
  if (!(c.lower() <= -1.0 && c.upper() > -1.0)) {
    err << "cos(pi_d) enclosed by [" << c.lower() << ", " << c.upper() << "]";
    return err.str();
  }
  // [1,2] * NaN must be empty, not [0,0].
  const Interval nan_prod = Interval(1.0, 2.0) * Interval(std::numeric_limits<double>::quiet_NaN());
  if (!IsEmpty(nan_prod)) {
    err << "[1,2] * NaN gave [" << nan_prod.lower() << ", " << nan_prod.upper() << "]";
    return err.str();
  }
  return {};
}

}  // namespace fbv::bounds

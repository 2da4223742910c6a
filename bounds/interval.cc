#include "bounds/interval.h"

#include <cfenv>
#include <cmath>
#include <sstream>

namespace fbv::bounds {

Interval Exact(long long num, long long den) {
  // Volatile: the conversions and the division must happen at run time, in upward mode. An integer
  // beyond 2^53 may not be a double: enclose it by the neighbours of its conversion (1 ulp error).
  const auto enclose = [](long long v) {
    volatile double dv = static_cast<double>(v);
    const double d = dv;
    constexpr long long kExactLimit = 1LL << 53;
    if (v >= -kExactLimit && v <= kExactLimit) return Interval(d);
    return Interval(std::nextafter(d, -INFINITY), std::nextafter(d, INFINITY), true);
  };
  return enclose(num) / enclose(den);
}

Interval Pi() { return boost::numeric::interval_lib::pi<Interval>(); }

namespace {

/// Checks one enclosure; appends "what: [lo, hi]" to err and returns false when ok is false.
bool Check(bool ok, const char* what, double lo, double hi, std::ostringstream& err) {
  if (!ok) err << what << " enclosed by [" << std::hexfloat << lo << ", " << hi << "]";
  return ok;
}

/// The self-test for one interval type I (Interval, or FastInterval inside an UpwardScope), with
/// operands as literals (`one`, `three`, ... are compile-time constants) or read from volatiles.
template <typename I>
bool SelfTestOne(double one, double two, double three, double tenth, double pid, const char* kind,
                 std::ostringstream& err) {
  using std::cos;
  using std::sqrt;
  err << kind << ": ";
  // 1/3: the tightest enclosure is [0x1.5555555555555p-2, 0x1.5555555555556p-2].
  const I third = I(one) / I(three);
  if (!Check(third.lower() == 0x1.5555555555555p-2 && third.upper() == 0x1.5555555555556p-2, "1/3",
             third.lower(), third.upper(), err))
    return false;
  // Ten copies of the double 0.1 sum exactly to 1 + 5.55e-17 (round-to-nearest gives 1 - 1.1e-16).
  I sum(0.0);
  for (int i = 0; i < 10; ++i) sum += I(tenth);
  if (!Check(sum.lower() <= 1.0 && sum.upper() > 1.0, "sum of ten 0.1", sum.lower(), sum.upper(), err))
    return false;
  // sqrt(2): the tightest enclosure is [0x1.6a09e667f3bccp+0, 0x1.6a09e667f3bcdp+0].
  const I r2 = sqrt(I(two));
  if (!Check(r2.lower() == 0x1.6a09e667f3bccp+0 && r2.upper() == 0x1.6a09e667f3bcdp+0, "sqrt(2)",
             r2.lower(), r2.upper(), err))
    return false;
  // cos at the double nearest pi: the true value -1 + 7.5e-33 must be inside, and -1 too.
  const I c = cos(I(pid));
  if (!Check(c.lower() <= -1.0 && c.upper() > -1.0, "cos(pi_d)", c.lower(), c.upper(), err)) return false;
  // [1,2] * NaN must be empty, not [0,0].
  const I nan_prod = I(one, two) * I(std::numeric_limits<double>::quiet_NaN());
  if (!Check(IsEmpty(nan_prod), "[1,2] * NaN", nan_prod.lower(), nan_prod.upper(), err)) return false;
  err.str("");
  return true;
}

}  // namespace

std::string RoundingSelfTest() {
  std::ostringstream err;
  if (std::fegetround() != FE_TONEAREST) return "the rounding mode is not round-to-nearest on entry";
  // Literal operands (GCC may fold these at compile time, which is what is being tested).
  if (!SelfTestOne<Interval>(1.0, 2.0, 3.0, 0.1, 3.141592653589793, "Interval, literals", err)) return err.str();
  // Run-time operands.
  volatile double one_v = 1.0, two_v = 2.0, three_v = 3.0, tenth_v = 0.1, pid_v = 3.141592653589793;
  const double one = one_v, two = two_v, three = three_v, tenth = tenth_v, pid = pid_v;
  if (!SelfTestOne<Interval>(one, two, three, tenth, pid, "Interval, run-time operands", err)) return err.str();
  if (std::fegetround() != FE_TONEAREST) return "an Interval operation left the rounding mode changed";
  {
    UpwardScope scope;
    if (std::fegetround() != FE_UPWARD) return "UpwardScope did not set upward rounding";
    if (!SelfTestOne<FastInterval>(1.0, 2.0, 3.0, 0.1, 3.141592653589793, "FastInterval, literals", err))
      return err.str();
    if (!SelfTestOne<FastInterval>(one, two, three, tenth, pid, "FastInterval, run-time operands", err))
      return err.str();
    if (std::fegetround() != FE_UPWARD) return "a FastInterval operation left upward rounding";
  }
  if (std::fegetround() != FE_TONEAREST) return "UpwardScope did not restore round-to-nearest";
  const Interval tenth_exact = Exact(1, 10);
  if (!(tenth_exact.lower() == std::nextafter(0.1, 0.0) && tenth_exact.upper() == 0.1)) {
    err << "Exact(1, 10) gave [" << std::hexfloat << tenth_exact.lower() << ", " << tenth_exact.upper() << "]";
    return err.str();
  }
  return {};
}

}  // namespace fbv::bounds

#include "bounds/verdict.h"

namespace fbv::bounds {

std::string ToString(Verdict v) {
  switch (v) {
    case Verdict::kCertified: return "CERTIFIED";
    case Verdict::kRefuted: return "REFUTED";
    case Verdict::kInconclusive: return "INCONCLUSIVE";
  }
  return "INCONCLUSIVE";
}

Finding CheckLessEq(const std::string& check, const Interval& lhs, const Interval& rhs,
                    const std::string& reason, const std::string& detail) {
  Finding f;
  f.check = check;
  f.detail = detail;
  if (IsEmpty(lhs) || IsEmpty(rhs) || !std::isfinite(lhs.upper()) || std::isnan(rhs.lower())) {
    f.reason = "nan";
    return f;
  }
  f.margin = rhs - lhs;
  // rhs may be +inf (a bound that does not bind, e.g. Lipf = 0): the margin's lower end decides.
  if (!std::isnan(f.margin.lower()) && f.margin.lower() >= 0.0) {
    f.verdict = Verdict::kCertified;
    f.reason.clear();
  } else {
    f.reason = reason;
  }
  return f;
}

Certificate Combine(std::vector<Finding> findings) {
  Certificate c;
  c.findings = std::move(findings);
  if (c.findings.empty()) return c;
  bool all = true;
  for (const Finding& f : c.findings) {
    if (f.verdict == Verdict::kRefuted) {
      c.verdict = Verdict::kRefuted;
      c.reason = f.reason;
      return c;
    }
    all = all && f.verdict == Verdict::kCertified;
  }
  if (all) {
    c.verdict = Verdict::kCertified;
    c.reason.clear();
    return c;
  }
  for (const Finding& f : c.findings)
    if (f.verdict != Verdict::kCertified) {
      c.reason = f.reason;
      break;
    }
  return c;
}

}  // namespace fbv::bounds

#include "bounds/branch_and_bound.h"

#include <stdexcept>

#include "bounds/engine/search.h"

namespace fbv::bounds {

std::string ToString(BnbStop stop) {
  switch (stop) {
    case BnbStop::kConverged: return "converged";
    case BnbStop::kDecided: return "decided";
    case BnbStop::kBoxBudget: return "box-limit";
    case BnbStop::kTimeBudget: return "time-limit";
    case BnbStop::kNotBisectable: return "not-bisectable";
    case BnbStop::kEmptyRegion: return "empty-region";
  }
  return "unknown";
}

std::string ToString(BudgetStop stop) {
  switch (stop) {
    case BudgetStop::kNotRun: return "not run";
    case BudgetStop::kConverged: return "converged";
    case BudgetStop::kBoxes: return "boxes";
    case BudgetStop::kSeconds: return "seconds";
  }
  return "unknown";
}

BudgetStop BudgetOf(BnbStop stop) {
  if (stop == BnbStop::kBoxBudget) return BudgetStop::kBoxes;
  if (stop == BnbStop::kTimeBudget) return BudgetStop::kSeconds;
  return BudgetStop::kConverged;
}

BudgetStop Worse(BudgetStop a, BudgetStop b) { return static_cast<int>(a) >= static_cast<int>(b) ? a : b; }

BnbResult Maximize(const Objective& f, const Region& region, const BnbOptions& o) {
  if (auto msg = region.Validate()) throw std::invalid_argument("Maximize: " + *msg);
  if (!f.enclose) throw std::invalid_argument("Maximize: objective without an enclosure");
  return engine::SearchSup(f, region, o);
}

BnbResult Minimize(const Objective& f, const Region& region, const BnbOptions& o) {
  Objective neg;
  neg.enclose = [&f](const IVec& b) { return -f.enclose(b); };
  if (f.gradient) neg.gradient = [&f](const IVec& b) -> IVec { return -f.gradient(b); };
  if (f.at_point) neg.at_point = [&f](const Vec& p) { return -f.at_point(p); };
  if (f.hessian) neg.hessian = [&f](const IVec& b) -> IMat { return -f.hessian(b); };
  if (f.gradient_at_point) neg.gradient_at_point = [&f](const Vec& p) -> IVec { return -f.gradient_at_point(p); };
  BnbOptions no = o;
  if (o.threshold) no.threshold = -*o.threshold;
  if (o.stop_at_point) no.stop_at_point = -*o.stop_at_point;
  BnbResult r = Maximize(neg, region, no);
  r.enclosure = -r.enclosure;
  r.witness_value = -r.witness_value;
  return r;
}

}  // namespace fbv::bounds

#include "reports/eval_json.h"

#include <cmath>
#include <vector>

#include "clf/endi_problem.h"

namespace fbv::reports {

namespace {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json NumList(const bounds::Vec& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(Num(v[i]));
  return a;
}

}  // namespace

PointEvaluation EvaluatePoint(const bounds::Problem& p, const bounds::Vec& x) {
  PointEvaluation e;
  e.x = x;
  e.decay = bounds::DecayAt(p, x);
  if (const auto* endi = bounds::FindCapability<clf::EndiProblem>(p)) {
    e.lambda_degenerate = clf::MinimizeEndiG({x[0], x[1], x[2], x[3], x[4]}, true,
                                             endi->min_type_options().value_rel_tol).degenerate;
  }
  return e;
}

nlohmann::json PointEvaluationJson(const bounds::Problem& p, const PointEvaluation& e) {
  nlohmann::json j;
  j["problem"] = p.name();
  j["x"] = NumList(e.x);
  j["L"] = Num(e.decay.clf.value);
  nlohmann::json lam = nlohmann::json::array();
  for (double v : e.decay.clf.lambda_minimizers) lam.push_back(Num(v));
  j["lambda_minimizers"] = lam;
  j["lambda_degenerate"] = e.lambda_degenerate;
  j["w"] = Num(e.decay.w);
  j["u"] = NumList(e.decay.u);
  j["u_minimization"] = e.decay.exact ? "exact" : "candidate";
  nlohmann::json grads = nlohmann::json::array();
  for (const bounds::Vec& g : e.decay.clf.active_gradients) grads.push_back(NumList(g));
  j["active_gradients"] = grads;
  return j;
}

nlohmann::json BoxEvaluationJson(const bounds::Problem& p, const bounds::IVec& box,
                                 const bounds::Interval& L) {
  const bool ok = bounds::IsFinite(L);
  nlohmann::json j;
  j["problem"] = p.name();
  nlohmann::json b = nlohmann::json::array();
  for (int i = 0; i < box.size(); ++i) b.push_back({Num(box[i].lower()), Num(box[i].upper())});
  j["box"] = b;
  j["L"] = {{"lo", Num(ok ? L.lower() : NAN)}, {"hi", Num(ok ? L.upper() : NAN)}};
  j["rigorous"] = ok;
  return j;
}

}  // namespace fbv::reports

#include "verify/table_controller.h"

#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bounds/errors.h"

namespace fbv::verify {

bounds::local::InputTable ParseInputTable(const std::string& json_text, const std::string& source) {
  bounds::local::InputTable t;
  try {
    const nlohmann::json j = nlohmann::json::parse(json_text);
    if (j.value("format", std::string()) != "fbv-input-table")
      throw bounds::UsageError(source + ": not an input table (\"format\": \"fbv-input-table\" expected)");
    t.problem = j.value("problem", std::string());
    t.n = j.at("n").get<int>();
    t.m = j.at("m").get<int>();
    t.delta = j.at("delta").get<double>();
    t.ebar = j.value("ebar", 0.0);
    t.qbar = j.value("qbar", 0.0);
    for (const auto& c : j.at("cells")) {
      bounds::local::TableCell cell;
      const auto& box = c.at("box");
      const auto& u = c.at("u");
      if (static_cast<int>(box.size()) != t.n || static_cast<int>(u.size()) != t.m)
        throw bounds::UsageError(source + ": a cell has the wrong dimension");
      cell.box = bounds::IVec(t.n);
      for (int i = 0; i < t.n; ++i)
        cell.box[i] = bounds::Interval(box[i].at(0).get<double>(), box[i].at(1).get<double>());
      cell.u = Vec(t.m);
      for (int k = 0; k < t.m; ++k) cell.u[k] = u[k].get<double>();
      t.cells.push_back(std::move(cell));
    }
  } catch (const nlohmann::json::exception& e) {
    throw bounds::UsageError(source + ": malformed input table: " + e.what());
  }
  if (t.cells.empty()) throw bounds::UsageError(source + ": the input table has no cells");
  return t;
}

bounds::local::InputTable ReadInputTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw bounds::UsageError("cannot read the controller table '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseInputTable(ss.str(), path);
}

TableController::TableController(const bounds::local::InputTable& table, std::atomic<long>* outside)
    : table_(table), outside_(outside) {}

ControlStep TableController::Compute(const Vec& x) {
  ControlStep step;
  if (auto u = table_.Lookup(x)) {
    step.u = *u;
    return step;
  }
  if (outside_) outside_->fetch_add(1);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : table_.cells) {
    double d = 0.0;
    for (int i = 0; i < x.size(); ++i) {
      const double lo = c.box[i].lower(), hi = c.box[i].upper();
      const double gap = x[i] < lo ? lo - x[i] : (x[i] > hi ? x[i] - hi : 0.0);
      d += gap * gap;
    }
    if (d < best) {
      best = d;
      step.u = c.u;
    }
  }
  return step;
}

}  // namespace fbv::verify

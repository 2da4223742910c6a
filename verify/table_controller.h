#pragma once
/// @file
/// The certified input table of the local construction (bounds/constructions/local,
/// docs/theory.md 10.3) as a feedback for verify/simulate: kappa(xhat) = the input of the first
/// cell whose closed box contains xhat. A measurement outside every cell (impossible along a
/// trajectory the certificate covers) takes the input of the nearest cell (box distance) and is
/// counted, so a simulation can report it.

#include <atomic>
#include <memory>
#include <string>

#include "bounds/constructions/local/local_construction.h"
#include "verify/controllers.h"

namespace fbv::verify {

/// Parses the JSON of bounds::local::InputTable::ToJson. Throws bounds::UsageError naming the
/// file on a malformed table.
bounds::local::InputTable ParseInputTable(const std::string& json_text, const std::string& source);
/// Reads and parses a table file (bounds::UsageError when unreadable).
bounds::local::InputTable ReadInputTable(const std::string& path);

/// The table as a feedback. Thread-safe (stateless apart from the shared `outside` counter).
class TableController : public Controller {
 public:
  /// `table` must outlive the controller; `outside` (optional) counts lookups outside every cell.
  TableController(const bounds::local::InputTable& table, std::atomic<long>* outside = nullptr);
  ControlStep Compute(const Vec& x) override;
  void Reset() override {}

 private:
  const bounds::local::InputTable& table_;
  std::atomic<long>* outside_;
};

}  // namespace fbv::verify

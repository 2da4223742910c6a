#pragma once
/// @file
/// The one table of the paper's quantities (docs/theory.md 2.2): id (the JSON key and
/// Quantity::name), symbol, definition, the end the certificate uses, and where docs/theory.md
/// defines it. The pipeline (ComputeQuantities), the JSON writer and the reports all read it.

#include <span>
#include <string_view>

#include "bounds/quantities.h"

namespace fbv::bounds {

/// One quantity of the paper's construction.
struct QuantityInfo {
  std::string_view id;          ///< "Lhat", ...: JSON key, Quantity::name
  std::string_view symbol;      ///< plain-text (Unicode) symbol, "L̂"
  std::string_view html;        ///< HTML symbol, "L&#770;"
  std::string_view definition;  ///< one line, Unicode
  RigorousSide side;            ///< the end the certificate uses
  std::string_view theory;      ///< docs/theory.md section ("2.2", "2.3.2", ...)
};

/// Every quantity, in pipeline order (the order of Quantities::All()): Lhat, Sstar, Sreach,
/// Lhatstar, LipL, Lipf, Mtilde, shat, lhat, sstar, wbar.
std::span<const QuantityInfo> QuantityTable();

/// The entry with this id, or nullptr.
const QuantityInfo* FindQuantityInfo(std::string_view id);

/// A Quantity named `id` with the side of its table entry (not run yet). Throws std::logic_error
/// for an id not in the table.
Quantity NewQuantity(std::string_view id);

}  // namespace fbv::bounds

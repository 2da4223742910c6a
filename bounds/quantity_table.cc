#include "bounds/quantity_table.h"

#include <stdexcept>
#include <string>

namespace fbv::bounds {

std::span<const QuantityInfo> QuantityTable() {
  static constexpr QuantityInfo kTable[] = {
      {"Lhat", "L̂", "L&#770;", "sup over ‖x‖ ≤ S of L(x)", RigorousSide::kUpper, "2.2"},
      {"Sstar", "S*", "S<sup>*</sup>", "α1⁻¹(L̂): overshoot radius, {L ≤ L̂} ⊆ B(S*)", RigorousSide::kUpper, "2.3.1"},
      {"Sreach", "S_reach", "S<sub>reach</sub>",
       "a radius R with L > L̂ proven on R ≤ ‖x‖ ≤ R + ρ_m: samples from {L ≤ L̂} stay in B(R); used when S* "
       "is not enclosed (docs/theory.md 2.3.2)",
       RigorousSide::kUpper, "2.3.2"},
      {"Lhatstar", "L̂*", "L&#770;<sup>*</sup>", "sup over ‖x‖ ≤ S* (S_reach when S* is not enclosed) of L(x)",
       RigorousSide::kUpper, "2.2"},
      {"LipL", "Lip_L", "Lip<sub>L</sub>", "Lipschitz constant of L on B(R_c)", RigorousSide::kUpper, "2.2"},
      {"Lipf", "Lip_f", "Lip<sub>f</sub>", "sup over u ∈ U of the Lipschitz constant of f(·, u) on B(R_c)",
       RigorousSide::kUpper, "2.2"},
      {"Mtilde", "M̃", "M&#771;", "sup over ‖x‖ ≤ R_c, u ∈ U of ‖f(x, u)‖", RigorousSide::kUpper, "2.2"},
      {"shat", "ŝ", "s&#770;", "s − ê − q̂", RigorousSide::kLower, "2.2"},
      {"lhat", "ℓ̂", "&#8467;&#770;", "α1(ŝ) = inf over ‖x‖ ≥ ŝ of L(x)", RigorousSide::kLower, "2.2"},
      {"sstar", "s*", "s<sup>*</sup>", "α2⁻¹(ℓ̂/4): core radius, B(s*) ⊆ {L ≤ ℓ̂/4}", RigorousSide::kLower, "2.2"},
      {"wbar", "w̄", "w&#772;", "inf over s*/2 ≤ ‖x‖ ≤ R_c of w(x) (erratum E1)", RigorousSide::kLower, "2.2"},
  };
  return kTable;
}

const QuantityInfo* FindQuantityInfo(std::string_view id) {
  for (const QuantityInfo& q : QuantityTable())
    if (q.id == id) return &q;
  return nullptr;
}

Quantity NewQuantity(std::string_view id) {
  const QuantityInfo* info = FindQuantityInfo(id);
  if (!info) throw std::logic_error("NewQuantity: '" + std::string(id) + "' is not in the quantity table");
  Quantity q;
  q.name = std::string(id);
  q.side = info->side;
  return q;
}

}  // namespace fbv::bounds

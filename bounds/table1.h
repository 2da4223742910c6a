#pragma once
/// @file
/// Table 1 of the seed, per method, in two columns (docs/theory.md 3.5): the bound as printed in the
/// paper, and the provable bound [D]; each row names the errata of docs/theory.md section 5 that change
/// it. Inputs are the rigorous ends of the quantities (wbar, lhat, sstar: lower; LipL, Lipf,
/// Mtilde, Lhatstar: upper), so the lower end of a provable row is a certified admissible limit
/// ("every value <= it is admissible"). Paper values are reproductions, never certified.

#include <optional>
#include <string>
#include <vector>

#include "bounds/interval.h"
#include "bounds/method.h"

namespace fbv::bounds {

/// Rigorous ends of the quantities plus the method parameters. Units: docs/theory.md section 0.
struct Table1Inputs {
  Interval delta{0.1};   ///< sampling period [t]
  Interval wbar{0.0};    ///< lower bound [L]/[t]
  Interval LipL{0.0};    ///< upper bound [L]/[x]
  Interval Lipf{0.0};    ///< upper bound 1/[t]
  Interval Mtilde{0.0};  ///< upper bound [x]/[t]
  Interval lhat{0.0};    ///< lower bound [L]
  Interval sstar{0.0};   ///< lower bound [x]
  Interval Lhatstar{0.0};///< upper bound [L]
  Interval ehat{0.05}, qhat{0.05}, s{0.4};
  Interval r{0.1};       ///< DiA aiming radius [x]
  Interval alpha{0.1};   ///< InfC parameter
};

/// One row: a bound as printed and as provable.
struct BoundEntry {
  std::string key;                  ///< JSON key: ebar, qbar, delta, r, alpha, chi, ...
  std::string label;                ///< the formula in words
  std::optional<Interval> paper;    ///< the seed's formula (nullopt: undefined in the seed)
  std::optional<Interval> provable; ///< provable version (nullopt: none, see note)
  std::vector<std::string> errata;  ///< docs/theory.md section 5 ids changing this number
  std::string note;
  /// "upper-limit": admissible values are <= the bound (its lower end is certified);
  /// "lower-limit": admissible values are >= it (upper end certified); "value": an upper bound of
  /// a count or a derived number (upper end rigorous), e.g. N_T.
  std::string kind = "upper-limit";
};

/// Table 1 for one method.
struct MethodTable {
  Method method = Method::kObc;
  std::vector<BoundEntry> rows;
  /// "" or a statement such as "no certified (r, delta)" (DiA, P1).
  std::string status;
  /// The certified pair (ebar, qbar) used for the certificate (lower ends), when the method has one.
  std::optional<Interval> ebar_certified, qbar_certified;
  /// Largest delta admissible by the method's delta conditions (upper limit, lower end certified).
  std::optional<Interval> delta_limit;
  /// Decay fraction beta of Lemma 1 for the certificate.
  double beta = 0.25;
  /// Looks a row up by key (nullptr when absent).
  const BoundEntry* Find(const std::string& key) const;
};

/// Erratum of docs/theory.md section 5.
struct Erratum {
  std::string id, location, correction;
};
/// The errata list of docs/theory.md section 5 (ids E1-E20, P1, P2, E6b, E6c, E8a-c).
const std::vector<Erratum>& Errata();

/// Table 1 rows of `method`.
MethodTable CalcTable1(Method method, const Table1Inputs& in);
/// The same for the method named "obc", "dia" or "infc" (the edges: tests, files). Throws
/// std::invalid_argument for any other name.
MethodTable CalcTable1(const std::string& method, const Table1Inputs& in);

}  // namespace fbv::bounds

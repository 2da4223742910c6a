#pragma once
/// @file
/// docs/result_schema.json, compiled into the library, and a validator for the subset of JSON
/// Schema (draft 2020-12) that file uses. `bounds-check report` validates a result document
/// against it before rendering (reports::ReadResultFile).
///
/// Debian 12 packages one C++ validator, libvalijson-dev (header-only), but its package depends
/// on Qt 5, POCO, MariaDB, RapidJSON, JsonCpp and PicoJSON (66 packages on a minimal system), so
/// the subset below is checked here instead.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fbv::reports {

/// The parsed docs/result_schema.json (embedded at build time).
const nlohmann::json& ResultSchema();

/// One way a document breaks the schema: where (an RFC 6901 JSON pointer, "" for the whole
/// document, e.g. "/provenance/machine/cores") and what ("expected type \"integer\", got string").
struct SchemaViolation {
  std::string pointer;
  std::string message;
};

/// Every violation of `schema` by `doc`, in document order. Keywords checked: type (string or
/// list; "integer" is a number without fractional part), enum, const, required, properties,
/// additionalProperties, items (one schema for every element), $ref to "#/$defs/NAME" of
/// `schema`, allOf, if/then/else. Annotations ($schema, $id, $defs, title, description,
/// schema_version) are ignored. Any other keyword in the schema throws std::logic_error, so
/// the schema cannot grow a rule the validator would silently skip.
std::vector<SchemaViolation> ValidateAgainstSchema(const nlohmann::json& doc, const nlohmann::json& schema);

}  // namespace fbv::reports

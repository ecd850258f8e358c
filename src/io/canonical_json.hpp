// src/io/canonical_json.hpp - RFC 8785 canonical text of a parsed JSON value
// (src/io/digest.hpp: canonical_json), for the library's own documents.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace plumb::detail {

/// The RFC 8785 text of `value` (plumb::canonical_json). Throws
/// std::invalid_argument on a number that is not finite, which parsed JSON
/// never holds.
std::string canonical_json(const nlohmann::json& value);

}  // namespace plumb::detail

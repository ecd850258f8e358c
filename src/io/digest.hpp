// src/io/digest.hpp - SHA-256 digests: of a source file, recorded in a
// calibration table so that a table names the exact stand data it came
// from, and of a JSON document's canonical form (RFC 8785, the JSON
// Canonicalization Scheme), so that a table carries a digest of its own
// content that survives re-indentation and key reordering (docs/formats.md,
// "Content digest"). SHA-256 is computed here (FIPS 180-4, 60 lines,
// tested against FIPS's examples and coreutils' sha256sum) rather than taken
// from OpenSSL's libcrypto: the library is static, and every library it
// links is one that each program using it must link too.
#pragma once

#include <string>
#include <string_view>

namespace plumb {

/// Lower-case hexadecimal SHA-256 of `bytes` (64 characters).
std::string sha256_hex(std::string_view bytes);

/// The canonical text of a JSON document (RFC 8785): no whitespace; object
/// members sorted by their names' UTF-16 code units; strings with only `"`,
/// `\` and the control characters escaped (\b \t \n \f \r, else \u00xx in
/// lower-case hex), everything else as UTF-8; every number, integer or not,
/// read as an IEEE double and written as ECMAScript's Number.toString writes
/// it (the shortest digits that read back to the same double: 4.5, 1e+30,
/// 1e-7, 100, -0 as 0). A syntax error or a number out of range is a
/// DataError naming `file`.
std::string canonical_json(std::string_view text, const std::string& file);

}  // namespace plumb

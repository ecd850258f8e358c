// src/core/text_escape.hpp - metadata (a sensor id, a file name) written into one
// line of an output or a message: a '#' comment of a CSV, a LAS ~O line, a
// line on standard error.
#pragma once

#include <string>
#include <string_view>

namespace plumb {

/// `text` as one line of UTF-8 text: a line feed written as the two
/// characters "\n", a carriage return as "\r", every other control character
/// (U+0000 to U+001F but the tab, and U+007F) and every byte that is not part
/// of well-formed UTF-8 (a file name in another encoding) as "\xNN";
/// everything else as it is.
std::string one_line(std::string_view text);

/// True when `text` holds something one_line() would rewrite.
bool has_control_characters(std::string_view text);

/// True when `text` is well-formed UTF-8 (RFC 3629: no overlong form, no
/// surrogate, nothing above U+10FFFF), as JSON requires of its strings.
bool is_valid_utf8(std::string_view text);

}  // namespace plumb

// Private helper of the readers: line trimming (whole-file input is cambench/core/files.h).
#pragma once

#include <string_view>

namespace cambench::detail {

// Without leading and trailing blanks, tabs and carriage returns (CRLF files).
std::string_view trim_line(std::string_view s);

// Every reader refuses a UTF-8 byte-order mark at the start alike, with this message after
// "FILE:1: " (it would otherwise hide inside the first keyword or be skipped by one reader only).
inline constexpr std::string_view kByteOrderMarkMessage =
    "the file starts with a UTF-8 byte-order mark: save it without one";
inline bool starts_with_byte_order_mark(std::string_view text) { return text.substr(0, 3) == "\xEF\xBB\xBF"; }

}  // namespace cambench::detail

// Private helper of the readers: line trimming (whole-file input is cambench/core/files.h).
#pragma once

#include <string_view>

namespace cambench::detail {

// Without leading and trailing blanks, tabs and carriage returns (CRLF files).
std::string_view trim_line(std::string_view s);

// The byte-order-mark refusal every reader shares is in cambench/core/files.h.

}  // namespace cambench::detail

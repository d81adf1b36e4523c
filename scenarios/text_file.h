// Private helper of the readers: line trimming (whole-file input is cambench/base/files.h).
#pragma once

#include <string_view>

namespace cambench::detail {

// Without leading and trailing blanks, tabs and carriage returns (CRLF files).
std::string_view trim_line(std::string_view s);

// The byte-order-mark refusal every reader shares is in cambench/base/files.h.

}  // namespace cambench::detail

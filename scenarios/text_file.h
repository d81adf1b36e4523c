// Private helpers of the readers: whole-file input and line trimming.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace cambench::detail {

// The file's bytes, or nothing when it cannot be opened.
std::optional<std::string> read_text_file(const std::string& path);

// Without leading and trailing blanks, tabs and carriage returns (CRLF files).
std::string_view trim_line(std::string_view s);

}  // namespace cambench::detail

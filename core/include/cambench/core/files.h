// Whole-file input and output shared by the readers, the runner and the trainer: reads that name the
// file when they fail, and writes that a reader never sees half done.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace cambench {

// The file's bytes, or nothing when it cannot be opened.
std::optional<std::string> read_text_file(const std::filesystem::path& path);
// The file's bytes; throws std::runtime_error "PATH: cannot be read".
std::string read_file(const std::filesystem::path& path);
// Writes PATH.tmp and renames it over PATH; a device or pipe (/dev/stdout, a FIFO) is written in place,
// since renaming onto it would replace it. Throws std::runtime_error naming the file; a failed write
// leaves no PATH.tmp behind.
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace cambench

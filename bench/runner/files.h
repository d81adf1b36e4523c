// File helpers shared by the runner and the trainer: whole-file reads, writes that a reader never
// sees half done, and the host and date recorded in provenance.
#pragma once

#include <filesystem>
#include <string>

namespace cambench {

// Throws std::runtime_error naming the file when it cannot be read.
std::string read_file(const std::filesystem::path& path);
// Writes PATH.tmp and renames it over PATH.
void write_atomically(const std::filesystem::path& path, const std::string& content);
std::string utc_now();  // 2026-12-13T01:02:03Z
std::string host_name();

}  // namespace cambench

// Whole-file input and output shared by the readers, the runner and the trainer: reads that name the
// file when they fail, and writes that a reader never sees half done.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace cambench {

// The largest file read whole by default (a bank of a million scenarios is about 1.5 GB).
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{4} << 30;

// Every reader refuses a UTF-8 byte-order mark at the start alike, with this message after
// "FILE:1: " (it would otherwise hide inside the first keyword or be skipped by one reader only).
inline constexpr std::string_view kByteOrderMarkMessage =
    "the file starts with a UTF-8 byte-order mark: save it without one";
inline bool starts_with_byte_order_mark(std::string_view text) { return text.substr(0, 3) == "\xEF\xBB\xBF"; }

// The file's bytes, or nothing when it cannot be opened. Throws std::runtime_error naming the file
// when it holds more than max_bytes (a regular file before anything is read, a pipe or a device once
// that much is read: /dev/zero would otherwise grow memory without end) or a NUL byte (with its line
// and column: no format read here is binary), and for a directory.
std::optional<std::string> read_text_file(const std::filesystem::path& path,
                                          std::uintmax_t max_bytes = kMaxTextFileBytes);
// The file's bytes; throws std::runtime_error "PATH: cannot be read".
std::string read_file(const std::filesystem::path& path);
// Writes PATH.tmp and renames it over PATH; a device or pipe (/dev/stdout, a FIFO) is written in place,
// since renaming onto it would replace it. Throws std::runtime_error naming the file; a failed write
// leaves no PATH.tmp behind.
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

// An exclusive claim on an output folder while the object lives: a lock on FOLDER/.cambench.lock (an
// empty file, left in place). A second claim, from another process or this one, is refused at once, so
// two runs never interleave their rows; the kernel drops the lock when its holder ends, however it ends
// (kill -9 included), so an interrupted run can always be resumed.
class FolderLock {
 public:
  // Creates FOLDER if needed. Throws std::runtime_error "FOLDER is in use by another cambench run ...",
  // or naming the lock file when it cannot be made or locked.
  explicit FolderLock(const std::filesystem::path& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace cambench

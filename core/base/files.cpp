#include "cambench/base/files.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace cambench {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse_size(const fs::path& path, std::uintmax_t max_bytes) {
  throw std::runtime_error(path.string() + ": larger than " + std::to_string(max_bytes) +
                           " bytes, more than a file of this kind holds");
}

// Every format cambench reads is text: a NUL byte means a binary file or a device (/dev/zero,
// /dev/urandom), refused where it is found rather than read to the size bound.
[[noreturn]] void refuse_nul(const fs::path& path, std::string before, std::string_view chunk,
                             std::size_t at) {
  before.append(chunk.substr(0, at));
  const auto line = 1 + std::count(before.begin(), before.end(), '\n');
  const std::size_t last_newline = before.rfind('\n');
  const std::size_t column = before.size() - (last_newline == std::string::npos ? 0 : last_newline + 1) + 1;
  throw std::runtime_error(path.string() + ":" + std::to_string(line) + ":" + std::to_string(column) +
                           ": a NUL byte: not a text file (a binary file, or a device such as /dev/zero?)");
}

}  // namespace

std::optional<std::string> read_text_file(const fs::path& path, std::uintmax_t max_bytes) {
  // A directory opens as a stream that reads nothing: it would pass for an empty file.
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_directory(status)) throw std::runtime_error(path.string() + ": is a directory, not a file");
  // A regular file's size is known before a byte is read; a pipe or a device is bounded as it is read.
  if (fs::is_regular_file(status)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > max_bytes) refuse_size(path, max_bytes);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text;
  std::string chunk(std::size_t{1} << 16, '\0');
  while (in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0) {
    const std::string_view read(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (const std::size_t at = read.find('\0'); at != std::string_view::npos)
      refuse_nul(path, text, read, at);
    if (text.size() + read.size() > max_bytes) refuse_size(path, max_bytes);
    text.append(read);
  }
  if (in.bad())
    throw std::runtime_error(path.string() + ": reading failed after " + std::to_string(text.size()) +
                             " bytes");
  return text;
}

std::string read_file(const fs::path& path) {
  std::optional<std::string> text = read_text_file(path);
  if (!text) throw std::runtime_error(path.string() + ": cannot be read");
  return std::move(*text);
}

void write_file_atomically(const fs::path& path, std::string_view text) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!ec && fs::exists(status) && !fs::is_regular_file(status)) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(name + ": writing failed");
    return;
  }
  const std::string tmp = name + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(name + ": cannot write " + tmp);
    out << text;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(name + ": writing " + tmp + " failed");
    }
  }
  if (std::rename(tmp.c_str(), name.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(name + ": cannot rename " + tmp + " into place");
  }
}

FolderLock::FolderLock(const fs::path& folder) {
  fs::create_directories(folder);
  const fs::path path = folder / ".cambench.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path.string() + ": cannot be created (" + std::strerror(errno) + ")");
  // An open-file-description lock: unlike a classic POSIX lock it conflicts within a process too, and
  // closing some other descriptor of the file does not drop it.
  struct flock whole {};
  whole.l_type = F_WRLCK;
  whole.l_whence = SEEK_SET;
  if (::fcntl(fd_, F_OFD_SETLK, &whole) == 0) return;
  const int error = errno;
  ::close(fd_);
  fd_ = -1;
  if (error != EACCES && error != EAGAIN)
    throw std::runtime_error(path.string() + ": cannot be locked (" + std::strerror(error) + ")");
  throw std::runtime_error(
      folder.string() +
      " is in use by another cambench run (it holds .cambench.lock there): wait for it to "
      "finish, or choose another folder");
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing drops the lock
}

}  // namespace cambench

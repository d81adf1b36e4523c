#include "cambench/core/files.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cambench {

namespace fs = std::filesystem;

std::optional<std::string> read_text_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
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

}  // namespace cambench

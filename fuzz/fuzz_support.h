// Shared by the libFuzzer harnesses: the input as text. Each harness calls one reader on arbitrary
// bytes and lets through only the errors that reader documents; anything else (another exception, a
// crash, a sanitizer report, a broken round trip) ends the run as a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

namespace cambench::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A property that must hold on every input: abort (a finding) when it does not.
inline void require(bool property) {
  if (!property) std::abort();
}

}  // namespace cambench::fuzz

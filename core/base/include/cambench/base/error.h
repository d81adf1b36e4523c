// The base of the errors cambench raises about what it reads and what it computes (a file's bad line,
// a refused plug-in, a failed integration): `catch (const cambench::Error&)` takes them all, and the
// Python module maps each kind to an exception class of its own in one table.
#pragma once

#include <stdexcept>

namespace cambench {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cambench

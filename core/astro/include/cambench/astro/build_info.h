// Versions of the numerical libraries the astrodynamics is built with, for provenance records and
// benchmark contexts.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cambench {

// {"eigen", "3.4.0"}, {"sundials", "6.4.1"}, ... in a fixed order.
std::vector<std::pair<std::string, std::string>> library_versions();

}  // namespace cambench

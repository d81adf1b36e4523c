// Spec strings (`threshold(pc=1e-4)`, `j2+drag(cd=2.2)`), the number parsers and the force-model
// spec built on them. A parsed spec's canonical text parses to itself.
#include <stdexcept>

#include "cambench/astro/force_model.h"
#include "cambench/base/spec_string.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cambench;
  const std::string_view text = fuzz::as_text(data, size);
  try {
    const std::string canonical = parse_spec(text).to_string();
    fuzz::require(parse_spec(canonical).to_string() == canonical);
  } catch (const std::invalid_argument&) {
  }
  try {
    (void)parse_spec_sum(text);
  } catch (const std::invalid_argument&) {
  }
  try {
    (void)ForceModel::parse(text);
  } catch (const std::invalid_argument&) {
  }
  try {
    (void)parse_finite_double(text, "fuzz");
  } catch (const std::invalid_argument&) {
  }
  try {
    (void)parse_integer(text, "fuzz");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

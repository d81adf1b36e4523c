// The bank: one scenario (cambench/env/scenario.h) per JSON line (design §11, schema
// cambench.scenario/1).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cambench/base/error.h"
#include "cambench/env/scenario.h"

namespace cambench {

// "FILE:LINE: FIELD: what is wrong".
class BankError : public Error {
 public:
  using Error::Error;
};

inline constexpr std::string_view kScenarioSchema = "cambench.scenario/1";

// One JSON object on one line (no newline). Numbers are written in their shortest exact form and the
// fields in a fixed order, so reading and writing a line again gives the same bytes.
std::string scenario_to_json_line(const Scenario& scenario);
// Validates every field: schema, finite numbers, the force model and constants, positive radii and
// window, closed orbits with perigee above the surface (when surface_impacts), elements agreeing with
// the state.
Scenario scenario_from_json_line(std::string_view line, const std::string& file, int line_number);

std::vector<Scenario> read_bank(const std::string& path);
// The same from a bank's text already read (errors name `path`).
std::vector<Scenario> parse_bank(std::string_view text, const std::string& path);
// Writes to PATH.tmp and renames, so a failure never leaves a half-written bank (a device or pipe such
// as /dev/stdout is written directly).
void write_bank(const std::string& path, const std::vector<Scenario>& scenarios);
// The bytes write_bank writes: one line per scenario.
std::string bank_text(const std::vector<Scenario>& scenarios);

}  // namespace cambench

#include "cambench/astro/constants.h"

#include <stdexcept>

#include "cambench/base/format.h"

namespace cambench {
namespace {

// J3..J6 of EGM96 (unnormalised, J_n = -sqrt(2n+1) Cbar_n0); WGS84 and the poliastro set share them.
constexpr double kJ3 = -2.53265649e-6;
constexpr double kJ4 = -1.61962159e-6;
constexpr double kJ5 = -2.27296083e-7;
constexpr double kJ6 = 5.40681239e-7;

const std::vector<Constants>& all_sets() {
  static const std::vector<Constants> sets = {
      // design §4 default.
      {"egm96", 3.986004418e14, 6378136.3, {0, 0, 1.0826267e-3, kJ3, kJ4, kJ5, kJ6}},
      {"wgs84", 3.986004418e14, 6378137.0, {0, 0, 1.08262998905e-3, kJ3, kJ4, kJ5, kJ6}},
      // SGP4's WGS72 constants (Vallado); SGP4 uses only J2..J4, so J5 and J6 are zero.
      {"wgs72", 3.986008e14, 6378135.0, {0, 0, 1.082616e-3, -2.53881e-6, -1.65597e-6, 0, 0}},
      // poliastro's Earth (k, R, J2) for the cross-check oracle; J3..J6 as EGM96.
      {"poliastro", 3.986004418e14, 6378136.6, {0, 0, 1.08263e-3, kJ3, kJ4, kJ5, kJ6}},
  };
  return sets;
}

}  // namespace

const Constants& constants_by_name(std::string_view name) {
  for (const Constants& c : all_sets()) {
    if (c.name == name) return c;
  }
  std::string valid;
  for (const std::string& n : constants_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown constants set " + quoted_value(name) + " (valid: " + valid + ")");
}

std::vector<std::string> constants_names() {
  std::vector<std::string> names;
  for (const Constants& c : all_sets()) names.push_back(c.name);
  return names;
}

}  // namespace cambench

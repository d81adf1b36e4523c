// Named sets of Earth constants (design §4). The set's name goes into provenance, so a result can say
// exactly which mu, radius and zonal coefficients produced it.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace cambench {

struct Constants {
  std::string name;
  double mu_m3ps2 = 0.0;  // gravitational parameter
  double radius_m = 0.0;  // equatorial radius, also the "surface" for altitude checks
  // Unnormalised zonal coefficients: zonal[n] = J_n for n = 2..6 (zonal[0], zonal[1] unused, 0).
  std::array<double, 7> zonal{};
  double rotation_radps = 7.292115e-5;  // Earth rotation rate, for drag's co-rotating atmosphere

  double j(int n) const { return zonal.at(static_cast<std::size_t>(n)); }
  static constexpr int kMaxZonalDegree = 6;
};

// The named sets: "egm96" (default), "wgs84", "wgs72", "poliastro". Throws std::invalid_argument
// listing the valid names when `name` is unknown.
const Constants& constants_by_name(std::string_view name);
std::vector<std::string> constants_names();
inline const Constants& default_constants() { return constants_by_name("egm96"); }

}  // namespace cambench

// Reader of Space Navigator's scenario files (`collision*.env`, format in docs/reference.md):
// the window in MJD2000 days, then per object its name, epoch, osculating elements, gravitational
// parameters, radii and fuel. The first object is the protected one. Errors name file, line and field.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cambench/base/error.h"
#include "cambench/astro/kepler.h"

namespace cambench {

class SpaceNavigatorError : public Error {
 public:
  using Error::Error;
};

struct SpaceNavigatorObject {
  std::string name;
  double epoch_mjd2000 = 0.0;  // the epoch of the elements (for debris: its collision time)
  KeplerianElements elements;  // as written; i may exceed pi (the file's generator draws it in (0, 2 pi))
  double mu_central_m3ps2 = 0.0;
  double mu_self_m3ps2 = 0.0;
  double radius_m = 0.0;
  double safe_radius_m = 0.0;
  double fuel_mps = 0.0;
  int first_line = 0;  // line of the name, for messages
};

struct SpaceNavigatorFile {
  std::string source;
  double start_mjd2000 = 0.0;
  double end_mjd2000 = 0.0;
  std::vector<SpaceNavigatorObject> objects;  // objects[0] is PROTECTED
};

// Throws SpaceNavigatorError.
SpaceNavigatorFile read_space_navigator_file(const std::string& path);
SpaceNavigatorFile parse_space_navigator(std::string_view text, const std::string& source);

}  // namespace cambench

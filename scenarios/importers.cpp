#include "cambench/scenarios/importers.h"

#include <filesystem>

#include "cambench/core/format.h"
#include "cambench/core/kepler.h"

namespace cambench {

Scenario scenario_from_space_navigator(const SpaceNavigatorFile& f) {
  Scenario s;
  s.id = std::filesystem::path(f.source).stem().string();
  s.epoch_mjd2000 = f.start_mjd2000;
  s.duration_s = (f.end_mjd2000 - f.start_mjd2000) * 86400.0;
  s.force_model = "two-body";
  s.constants = "egm96";
  s.mu_m3ps2 = f.objects.front().mu_central_m3ps2;
  s.surface_impacts = false;  // Space Navigator's point-mass Earth (some debris have perigees inside it)
  for (const SpaceNavigatorObject& o : f.objects) {
    if (o.mu_central_m3ps2 != s.mu_m3ps2) {
      throw SpaceNavigatorError(f.source + ":" + std::to_string(o.first_line + 3) +
                                ": mu_central: " + format_double(o.mu_central_m3ps2) +
                                " differs from the protected object's " + format_double(s.mu_m3ps2));
    }
    ScenarioObject obj;
    obj.name = o.name;
    const double dt_s = (f.start_mjd2000 - o.epoch_mjd2000) * 86400.0;
    try {
      obj.state = kepler_propagate(elements_to_state(o.elements, s.mu_m3ps2), s.mu_m3ps2, dt_s);
    } catch (const std::invalid_argument& e) {
      throw SpaceNavigatorError(f.source + ":" + std::to_string(o.first_line + 2) +
                                ": elements: " + e.what());
    }
    obj.radius_m = o.radius_m;
    obj.fuel_mps = o.fuel_mps;
    s.objects.push_back(std::move(obj));
  }
  s.source.kind = "space-navigator";
  s.source.file = f.source;
  return s;
}

}  // namespace cambench

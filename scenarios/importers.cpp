#include "cambench/scenarios/importers.h"

#include <filesystem>

#include "cambench/core/collision_probability.h"
#include "cambench/core/constants.h"
#include "cambench/core/force_model.h"
#include "cambench/core/format.h"
#include "cambench/core/kepler.h"
#include "cambench/core/propagator.h"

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
    // Space Navigator gives each debris at its collision time.
    if (!s.objects.empty()) obj.nominal_tca_s = (o.epoch_mjd2000 - f.start_mjd2000) * 86400.0;
    s.objects.push_back(std::move(obj));
  }
  s.source.kind = "space-navigator";
  s.source.file = f.source;
  if (const auto p = scenario_problem(s))
    throw SpaceNavigatorError(f.source + ": " + p->field + ": " + p->what);
  return s;
}

Scenario scenario_from_cdm(const Cdm& cdm, const CdmImportOptions& options) {
  if (!(options.lead_days > 0.0)) throw std::invalid_argument("CDM import: the lead must be positive");
  const std::optional<double> hbr = cdm.hbr_m(options.hbr_m);
  if (!hbr) throw CdmError(cdm.source + ": no hard-body radius (no HBR key, no COMMENT HBR line): give one");
  // What Pc would refuse is not written to a bank (docs/collision_probability.md).
  if (const CombinedCovarianceCheck c = check_combined_covariance(combined_position_covariance(cdm));
      c.status == PcStatus::kInvalid) {
    throw CdmError(cdm.source +
                   ": the combined position covariance is not positive semi-definite (eigenvalues " +
                   format_double(c.eigenvalues.smallest) + " to " + format_double(c.eigenvalues.largest) +
                   " m^2) and too far from one to clip");
  }
  const Constants& constants = constants_by_name("egm96");
  const ForceModel model = ForceModel::parse(options.force_model, constants);
  const double lead_s = options.lead_days * 86400.0;
  Scenario s;
  s.id = std::filesystem::path(cdm.source).stem().string();
  s.epoch_mjd2000 = cdm.tca_mjd2000 - options.lead_days;
  s.duration_s = 2.0 * lead_s;
  s.force_model = model.spec();
  s.constants = constants.name;
  s.mu_m3ps2 = constants.mu_m3ps2;
  s.hbr_m = hbr;
  std::vector<CartesianState> at_tca;
  for (const CdmObject& o : cdm.objects) at_tca.push_back(o.state);
  Propagator back(model, lead_s, at_tca);
  back.propagate_to(0.0);
  for (std::size_t k = 0; k < cdm.objects.size(); ++k) {
    const CdmObject& o = cdm.objects[k];
    ScenarioObject obj;
    obj.name = o.name.empty() ? o.label : o.name;
    obj.state = back.state(static_cast<int>(k));
    obj.radius_m = 0.5 * *hbr;
    obj.fuel_mps = k == 0 ? options.fuel_mps : 0.0;
    obj.covariance_rtn = o.covariance_rtn;
    obj.covariance_epoch_s = lead_s;
    if (k > 0) obj.nominal_tca_s = lead_s;
    s.objects.push_back(std::move(obj));
  }
  s.source.kind = "cdm";
  s.source.file = cdm.source;
  s.source.message_id = cdm.message_id;
  if (const auto p = scenario_problem(s)) throw CdmError(cdm.source + ": " + p->field + ": " + p->what);
  return s;
}

}  // namespace cambench

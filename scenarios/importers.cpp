#include "cambench/scenarios/importers.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "cambench/astro/constants.h"
#include "cambench/astro/force_model.h"
#include "cambench/astro/kepler.h"
#include "cambench/astro/propagator.h"
#include "cambench/astro/time.h"
#include "cambench/base/format.h"
#include "cambench/conjunction/collision_probability.h"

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

namespace {

// The ranges both importers share; a refusal names the field.
bool import_options_valid(double lead_days, const std::string& force_model, std::optional<double> hbr_m,
                          double fuel_mps, std::string* error) {
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  // The window is twice the lead: at most the 30 days that generate's and screen's windows may span.
  if (!(lead_days > 0.0 && lead_days <= 15.0))
    return fail("lead_days: must be in (0, 15] days (the window, twice the lead, is at most 30 days)");
  if (hbr_m && !(*hbr_m > 0.0 && *hbr_m < 1e4)) return fail("hbr_m: must be in (0, 1e4) m");
  if (!(fuel_mps >= 0.0 && fuel_mps <= 1e4)) return fail("fuel_mps: must be in [0, 1e4] m/s");
  try {
    (void)ForceModel::parse(force_model);
  } catch (const std::invalid_argument& e) {
    return fail(std::string("force_model: ") + e.what());
  }
  return true;
}

template <typename Options>
void require_valid(const char* what, const Options& options) {
  if (std::string why; !options.IsValid(&why)) throw std::invalid_argument(std::string(what) + ": " + why);
}

}  // namespace

bool CdmImportOptions::IsValid(std::string* error) const {
  return import_options_valid(lead_days, force_model, hbr_m, fuel_mps, error);
}

bool TleImportOptions::IsValid(std::string* error) const {
  if (!import_options_valid(lead_days, force_model, hbr_m, fuel_mps, error)) return false;
  if (debris_motion != "force-model" && debris_motion != "sgp4") {
    if (error) *error = "debris_motion: " + quoted_value(debris_motion) + " is not force-model or sgp4";
    return false;
  }
  return true;
}

Scenario scenario_from_cdm(const Cdm& cdm, const CdmImportOptions& options) {
  require_valid("CDM import", options);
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

namespace {

// "25730_31979_20211002T024512": the pair and the TCA to the second.
std::string screening_id(std::int64_t protected_number, std::int64_t secondary_number, double tca_mjd2000) {
  std::string time = format_mjd2000_as_utc(tca_mjd2000).substr(0, 19);
  time.erase(std::remove_if(time.begin(), time.end(), [](char c) { return c == '-' || c == ':'; }),
             time.end());
  return std::to_string(protected_number) + "_" + std::to_string(secondary_number) + "_" + time;
}

std::string object_name(const TwoLineElementSet& tle) {
  const std::string number = std::to_string(tle.catalog_number);
  return tle.name.empty() ? "NORAD " + number : tle.name + " (" + number + ")";
}

}  // namespace

std::vector<Scenario> scenarios_from_screening(const TwoLineElementSet& protected_object,
                                               const std::string& protected_source,
                                               const std::vector<TwoLineElementSet>& candidates,
                                               const std::vector<std::string>& candidate_files,
                                               const std::vector<ScreenedConjunction>& conjunctions,
                                               Sgp4Mode mode, const TleImportOptions& options) {
  require_valid("TLE import", options);
  const bool sgp4_debris = options.debris_motion == "sgp4";
  const Constants& constants = constants_by_name("wgs72");
  const ForceModel model = ForceModel::parse(options.force_model, constants);
  const double lead_s = options.lead_days * 86400.0;
  const Sgp4 protected_sgp4(protected_object, mode);

  std::vector<Scenario> bank;
  for (const ScreenedConjunction& centre : conjunctions) {
    Scenario s;
    s.id = screening_id(protected_object.catalog_number, centre.catalog_number, centre.tca_mjd2000);
    s.debris_motion = options.debris_motion;
    s.epoch_mjd2000 = centre.tca_mjd2000 - options.lead_days;
    s.duration_s = 2.0 * lead_s;
    s.force_model = model.spec();
    s.constants = constants.name;
    s.mu_m3ps2 = constants.mu_m3ps2;
    s.hbr_m = options.hbr_m;
    // The debris in the window, each for its TCA nearest the middle, in the order of their TCAs.
    std::map<std::size_t, const ScreenedConjunction*> nearest;
    for (const ScreenedConjunction& c : conjunctions) {
      const double offset_s = (c.tca_mjd2000 - s.epoch_mjd2000) * 86400.0;
      if (offset_s < 0.0 || offset_s > s.duration_s) continue;
      const auto [it, fresh] = nearest.emplace(c.candidate, &c);
      if (!fresh && std::fabs(c.tca_mjd2000 - centre.tca_mjd2000) <
                        std::fabs(it->second->tca_mjd2000 - centre.tca_mjd2000))
        it->second = &c;
    }
    std::vector<const ScreenedConjunction*> members;
    for (const auto& [candidate, c] : nearest) members.push_back(c);
    std::sort(members.begin(), members.end(), [](const ScreenedConjunction* a, const ScreenedConjunction* b) {
      return a->tca_mjd2000 != b->tca_mjd2000 ? a->tca_mjd2000 < b->tca_mjd2000
                                              : a->catalog_number < b->catalog_number;
    });

    ScenarioObject own;
    own.name = object_name(protected_object);
    own.state = protected_sgp4.state_at_mjd2000(s.epoch_mjd2000);
    own.radius_m = 0.5 * options.hbr_m;
    own.fuel_mps = options.fuel_mps;
    s.objects.push_back(own);
    s.source.element_sets.emplace_back(protected_object.line1, protected_object.line2);
    std::set<std::string> files = {protected_source};
    // The protected object's path under the scenario's dynamics, at each debris' TCA (placement only).
    std::optional<Propagator> own_path;
    if (!sgp4_debris) own_path.emplace(model, 0.0, std::vector<CartesianState>{own.state});
    for (const ScreenedConjunction* c : members) {
      const double tca_s = (c->tca_mjd2000 - s.epoch_mjd2000) * 86400.0;
      const TwoLineElementSet& tle = candidates.at(c->candidate);
      ScenarioObject debris;
      debris.name = object_name(tle);
      if (sgp4_debris) {
        debris.state = Sgp4(tle, mode).state_at_mjd2000(s.epoch_mjd2000);
      } else {
        own_path->propagate_to(tca_s);
        const CartesianState& here = own_path->state(0);
        const CartesianState at_tca{
            here.position_m + (c->secondary_teme.position_m - c->protected_teme.position_m),
            here.velocity_mps + (c->secondary_teme.velocity_mps - c->protected_teme.velocity_mps)};
        Propagator back(model, tca_s, {at_tca});
        back.propagate_to(0.0);
        debris.state = back.state(0);
      }
      debris.radius_m = 0.5 * options.hbr_m;
      debris.nominal_tca_s = tca_s;
      s.objects.push_back(std::move(debris));
      s.source.element_sets.emplace_back(tle.line1, tle.line2);
      files.insert(candidate_files.at(c->candidate));
    }
    s.source.kind = "tle";
    for (const std::string& f : files) s.source.file += (s.source.file.empty() ? "" : "; ") + f;
    if (const auto p = scenario_problem(s))
      throw std::invalid_argument("scenario " + s.id + ": " + p->field + ": " + p->what);
    bank.push_back(std::move(s));
  }
  return bank;
}

}  // namespace cambench

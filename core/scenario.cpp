#include "cambench/core/scenario.h"

#include <cmath>

#include "cambench/core/constants.h"
#include "cambench/core/covariance.h"
#include "cambench/core/force_model.h"
#include "cambench/core/kepler.h"

namespace cambench {

namespace {

std::optional<ScenarioProblem> object_problem(const ScenarioObject& o, const std::string& path,
                                              double mu_m3ps2, double surface_radius_m) {
  const auto problem = [&](const char* field, std::string what) {
    return ScenarioProblem{path + "." + field, std::move(what)};
  };
  if (!o.state.position_m.allFinite() || !o.state.velocity_mps.allFinite())
    return problem("state", "not finite");
  KeplerianElements elements;
  try {
    elements = state_to_elements(o.state, mu_m3ps2);
  } catch (const std::invalid_argument& e) {
    return problem("state", e.what());
  }
  // Without a surface only a closed orbit is required (a radius of 0 makes the perigee check moot).
  if (const auto why = orbit_problem(elements, surface_radius_m)) return problem("state", *why);
  if (!(o.radius_m > 0.0) || !std::isfinite(o.radius_m)) return problem("radius_m", "must be positive");
  if (!(o.fuel_mps >= 0.0) || !std::isfinite(o.fuel_mps)) return problem("fuel_mps", "must not be negative");
  if (o.covariance_rtn) {
    // The position block is what collision probability reads; defects of the velocity part (the
    // CCSDS examples have one) are left as the source wrote them.
    if (!o.covariance_rtn->allFinite()) return problem("covariance_rtn", "not finite");
    if (const auto p = covariance_entry_problem(Mat3(o.covariance_rtn->topLeftCorner<3, 3>()))) {
      // Named by its place in the lower triangle, as the bank writes it.
      const int n = p->row * (p->row + 1) / 2 + p->col;
      return problem(("covariance_rtn[" + std::to_string(n) + "]").c_str(), p->what);
    }
  }
  if (!std::isfinite(o.covariance_epoch_s)) return problem("covariance_epoch_s", "not finite");
  if (o.nominal_tca_s && !std::isfinite(*o.nominal_tca_s)) return problem("nominal_tca_s", "not finite");
  return std::nullopt;
}

}  // namespace

std::optional<ScenarioProblem> scenario_problem(const Scenario& s) {
  if (s.id.empty()) return ScenarioProblem{"id", "empty"};
  // An id is a field of every CSV row and a part of messages: printable text of bounded length (UTF-8
  // is fine), never a control character that would cut or split a row.
  if (s.id.size() > kMaxScenarioIdBytes)
    return ScenarioProblem{"id", "longer than " + std::to_string(kMaxScenarioIdBytes) + " bytes"};
  for (const char c : s.id) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f)
      return ScenarioProblem{"id", "holds a control character (byte " + std::to_string(byte) + ")"};
  }
  if (!std::isfinite(s.epoch_mjd2000)) return ScenarioProblem{"epoch_mjd2000", "not finite"};
  if (!(s.duration_s > 0.0) || !std::isfinite(s.duration_s))
    return ScenarioProblem{"window.end_s", "must be after window.start_s"};
  if (s.duration_s > kMaxScenarioDurationS)
    return ScenarioProblem{
        "window.end_s", "the window is longer than a year (" + std::to_string(kMaxScenarioDurationS) + " s)"};
  Constants constants;
  try {
    constants = constants_by_name(s.constants);
  } catch (const std::invalid_argument& e) {
    return ScenarioProblem{"constants", e.what()};
  }
  if (!(s.mu_m3ps2 > 0.0) || !std::isfinite(s.mu_m3ps2))
    return ScenarioProblem{"mu_m3ps2", "must be positive"};
  constants.mu_m3ps2 = s.mu_m3ps2;
  try {
    (void)ForceModel::parse(s.force_model, constants);
  } catch (const std::invalid_argument& e) {
    return ScenarioProblem{"force_model", e.what()};
  }
  if (s.hbr_m && (!(*s.hbr_m > 0.0) || !std::isfinite(*s.hbr_m)))
    return ScenarioProblem{"hbr_m", "must be positive"};
  if (s.objects.empty()) return ScenarioProblem{"objects", "none (the first is the protected object)"};
  const double surface_radius_m = s.surface_impacts ? constants.radius_m : 0.0;
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const std::string path = "objects[" + std::to_string(k) + "]";
    if (auto p = object_problem(s.objects[k], path, s.mu_m3ps2, surface_radius_m)) return p;
  }
  return std::nullopt;
}

void validate(const Scenario& scenario) {
  if (const auto p = scenario_problem(scenario))
    throw InvalidScenario("scenario '" + scenario.id + "': " + p->field + ": " + p->what);
}

}  // namespace cambench

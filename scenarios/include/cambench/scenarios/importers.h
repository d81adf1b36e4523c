// Scenarios from other sources' files.
#pragma once

#include "cambench/astro/screening.h"
#include "cambench/scenarios/cdm.h"
#include "cambench/scenarios/scenario.h"
#include "cambench/scenarios/space_navigator.h"

namespace cambench {

// Space Navigator: the window's start is the epoch; every object, given at its own epoch, is carried
// there by two-body motion with the file's gravitational parameter (the files' dynamics), so the
// force model is `two-body` with mu overridden, and the Earth has no surface (surface_impacts =
// false), as in Space Navigator. The id is the file's stem.
// Throws SpaceNavigatorError when the objects disagree on mu or an element set is not an orbit.
Scenario scenario_from_space_navigator(const SpaceNavigatorFile& file);

struct CdmImportOptions {
  double lead_days = 1.0;          // the TCA falls this long after the scenario's epoch, (0, 30] days
  std::string force_model = "j2";  // used to carry both objects back from the TCA
  std::optional<double> hbr_m;     // overrides the CDM's hard-body radius, (0, 1e4) m
  double fuel_mps = 10.0;          // the protected object's budget, [0, 1e4] m/s

  // False, with the field and what is wrong in *error, for values outside those ranges or a force
  // model that does not parse.
  bool IsValid(std::string* error) const;
};

// A CDM: OBJECT1 is the protected object, OBJECT2 the debris; both are propagated back from the TCA
// to the epoch, the window is [0, 2 lead] (the TCA in its middle), the covariances are kept as the
// CDM gives them, holding at the TCA (covariance_epoch_s = lead), and the HBR is recorded, each
// object's radius being half of it. Throws CdmError when the CDM has no HBR and none is given,
// std::invalid_argument for invalid options.
Scenario scenario_from_cdm(const Cdm& cdm, const CdmImportOptions& options = {});

struct TleImportOptions {
  double lead_days = 1.0;          // each scenario's TCA falls this long after its epoch, (0, 30] days
  std::string force_model = "j2";  // moves the objects in the scenario (constants wgs72, SGP4's)
  double hbr_m = 10.0;             // element sets carry no size: the combined hard-body radius
  double fuel_mps = 10.0;          // the protected object's budget
  // "force-model": the debris are placed as below and move like the protected object. "sgp4": each
  // debris starts at its SGP4 state and moves by SGP4 in the environment (Scenario::debris_motion),
  // the protected object is integrated from its SGP4 state at the start; the encounters are then what
  // these mixed dynamics give (the protected object drifts from its SGP4 path by about 1 km a day).
  std::string debris_motion = "force-model";

  // As CdmImportOptions::IsValid, and debris_motion one of the two.
  bool IsValid(std::string* error) const;
};

// The scenarios of a screening (cambench/astro/screening.h), one per conjunction: its window is
// [TCA - lead, TCA + lead] and it holds the protected object and every screened debris with a TCA
// inside the window (a debris twice in a window: for the TCA nearest the middle). The protected object
// starts at its SGP4 state at the window's start, in TEME of that time (quasi-inertial over days);
// each debris is placed so that, moved by the scenario's force model, it meets the protected object at
// its TCA with SGP4's relative position and velocity there, then carried back to the start. So every
// encounter keeps SGP4's geometry (miss, relative velocity, RTN split) under the scenario's dynamics;
// its absolute place drifts from SGP4's by what the force model leaves out. Provenance: the element
// sets' lines and files. `protected_source` names where the protected set came from.
// Throws std::invalid_argument for invalid options, PropagationError when an object cannot be moved.
std::vector<Scenario> scenarios_from_screening(const TwoLineElementSet& protected_object,
                                               const std::string& protected_source,
                                               const std::vector<TwoLineElementSet>& candidates,
                                               const std::vector<std::string>& candidate_files,
                                               const std::vector<ScreenedConjunction>& conjunctions,
                                               Sgp4Mode mode, const TleImportOptions& options = {});

}  // namespace cambench

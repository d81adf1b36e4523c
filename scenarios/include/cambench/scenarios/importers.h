// Scenarios from other sources' files.
#pragma once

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
  double lead_days = 1.0;          // the TCA falls this long after the scenario's epoch
  std::string force_model = "j2";  // used to carry both objects back from the TCA
  std::optional<double> hbr_m;     // overrides the CDM's hard-body radius
  double fuel_mps = 10.0;          // the protected object's budget
};

// A CDM: OBJECT1 is the protected object, OBJECT2 the debris; both are propagated back from the TCA
// to the epoch, the window is [0, 2 lead] (the TCA in its middle), the covariances are kept as the
// CDM gives them, holding at the TCA (covariance_epoch_s = lead), and the HBR is recorded, each
// object's radius being half of it. Throws CdmError when the CDM has no HBR and none is given.
Scenario scenario_from_cdm(const Cdm& cdm, const CdmImportOptions& options = {});

}  // namespace cambench

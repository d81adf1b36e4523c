// Scenarios from other sources' files.
#pragma once

#include "cambench/scenarios/scenario.h"
#include "cambench/scenarios/space_navigator.h"

namespace cambench {

// Space Navigator: the window's start is the epoch; every object, given at its own epoch, is carried
// there by two-body motion with the file's gravitational parameter (the files' dynamics), so the
// force model is `two-body` with mu overridden, and the Earth has no surface (surface_impacts =
// false), as in Space Navigator. The id is the file's stem.
// Throws SpaceNavigatorError when the objects disagree on mu or an element set is not an orbit.
Scenario scenario_from_space_navigator(const SpaceNavigatorFile& file);

}  // namespace cambench

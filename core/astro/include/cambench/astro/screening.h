// Conjunction screening of one protected object against a catalog of element sets, all moved by SGP4.
//
// The sieve: (1) an apogee/perigee filter drops objects whose radial shell over the window does not
// come within the threshold of the protected object's; (2) a time filter walks each remaining pair
// with steps the distance cannot close in (|d'(t)| <= |v_rel| <= the pair's speed bound), so it skips
// no time at which the pair can be within the threshold; (3) where it could be, 10 s samples of the
// closest-approach switching function g(t) = dr.dv locate each rising zero, refined to 1 us by
// bracketing (Illinois regula falsi), then moved to the minimum of the positions' distance, since
// SGP4's velocities are not exactly its positions' derivative (that zero can lie a tenth of a second
// from the minimum for slow, distant pairs). A closest approach is such a minimum inside the window
// with the distance at or below the threshold. A minimum at the window's start or end (a pair still
// closing at the end, or parting from the start) is not one: its closest approach lies outside the
// window. Objects moving together within the threshold (below 1 mm/s apart: an element set repeated
// under another number) are reported once, at the first sample that sees them, flagged co_moving.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cambench/astro/sgp4.h"
#include "cambench/astro/tle.h"
#include "cambench/base/types.h"

namespace cambench {

struct ScreeningOptions {
  double start_mjd2000 = 0.0;       // window start, UTC days since 2000-01-01
  double duration_s = 86400.0;      // window length, > 0 and at most 30 days
  double threshold_m = 10000.0;     // report approaches at or within this distance, (0, 1e7] m
  double fine_step_s = 10.0;        // sampling of g where the pair could be close, [0.1, 60] s
  double shell_margin_m = 30000.0;  // added to the threshold in the apogee/perigee filter, >= 0
  int threads = 1;                  // candidates shared out; results do not depend on it
  Sgp4Mode mode = Sgp4Mode::kImproved;

  bool IsValid(std::string* error) const;
};

struct ScreenedConjunction {
  std::size_t candidate = 0;  // index into the candidates given
  std::int64_t catalog_number = 0;
  double tca_mjd2000 = 0.0;
  double tca_s = 0.0;  // from the window's start
  double miss_m = 0.0;
  double relative_speed_mps = 0.0;
  Vec3 miss_rtn_m = Vec3::Zero();  // the secondary's offset in the protected object's radial,
                                   // in-track and cross-track axes
  CartesianState protected_teme;   // both states at TCA, TEME of each set's epoch
  CartesianState secondary_teme;
  bool co_moving = false;  // the objects move together: no approach, reported where first seen
};

struct ScreeningSummary {
  std::size_t candidates = 0;
  std::size_t same_object = 0;            // skipped: the protected object's own catalog number
  std::size_t failed = 0;                 // SGP4 failed inside the window (decayed, ...): not screened
  std::size_t passed_shell_filter = 0;    // survived the apogee/perigee filter
  std::size_t pairs_with_close_time = 0;  // the time filter found a time they could be close
  std::size_t conjunctions = 0;
  long sgp4_evaluations = 0;
  std::vector<std::string> failures;  // "NUMBER (NAME): what SGP4 said", in candidate order

  std::string BriefReport() const;
};

struct ScreeningResult {
  std::vector<ScreenedConjunction> conjunctions;  // by TCA, then catalog number
  ScreeningSummary summary;
};

// Throws std::invalid_argument for invalid options and Sgp4Error when the protected object itself
// cannot be propagated over the window.
ScreeningResult screen_conjunctions(const TwoLineElementSet& protected_object,
                                    const std::vector<TwoLineElementSet>& candidates,
                                    const ScreeningOptions& options);

}  // namespace cambench

// The TLE reader, and SGP4 on every element set it accepts: a state is finite whenever SGP4 says it
// is fine, and an accepted set's own lines parse again to the same set. Then the screening of the
// first accepted set against the next few over an hour: every conjunction reported lies in the
// window, within the threshold, in time order, and a co-moving one is below 1 mm/s.
#include <algorithm>
#include <cmath>

#include "cambench/astro/screening.h"
#include "cambench/astro/sgp4.h"
#include "cambench/astro/tle.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cambench;
  std::vector<TwoLineElementSet> sets;
  try {
    sets = parse_tle_text(fuzz::as_text(data, size), "fuzz.tle");
  } catch (const TleError&) {
    return 0;
  }
  for (const TwoLineElementSet& tle : sets) {
    const TwoLineElementSet again = parse_tle(tle.line1, tle.line2);
    fuzz::require(again.catalog_number == tle.catalog_number && again.epoch_mjd2000 == tle.epoch_mjd2000 &&
                  again.mean_motion_rev_per_day == tle.mean_motion_rev_per_day);
    const Sgp4 sgp4(tle);
    for (const double minutes : {0.0, 1.0, -1440.0, 1440.0, 1e5}) {
      const Sgp4State s = sgp4.evaluate_minutes(minutes);
      fuzz::require(!s.ok() || s.teme.is_finite());
      fuzz::require(s.error_code >= 0 && s.error_code <= 7 && s.error_code != 5);
    }
  }
  if (sets.size() < 2) return 0;
  ScreeningOptions options;
  options.start_mjd2000 = sets.front().epoch_mjd2000;
  options.duration_s = 3600.0;
  options.threshold_m = 1e5;
  if (!options.IsValid(nullptr)) return 0;  // an epoch outside the century the screening takes
  const std::vector<TwoLineElementSet> against(sets.begin() + 1, sets.begin() + std::min<std::size_t>(sets.size(), 9));
  ScreeningResult result;
  try {
    result = screen_conjunctions(sets.front(), against, options);
  } catch (const Sgp4Error&) {
    return 0;  // the protected object itself cannot be moved over the window
  }
  double previous_tca = 0.0;
  for (const ScreenedConjunction& c : result.conjunctions) {
    fuzz::require(c.tca_s >= 0.0 && c.tca_s <= options.duration_s && c.tca_s >= previous_tca);
    fuzz::require(c.miss_m >= 0.0 && c.miss_m <= options.threshold_m && std::isfinite(c.relative_speed_mps));
    fuzz::require(!c.co_moving || c.relative_speed_mps <= 1e-3);
    previous_tca = c.tca_s;
  }
  fuzz::require(result.summary.conjunctions == result.conjunctions.size());
  return 0;
}

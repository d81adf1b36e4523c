// The TLE reader, and SGP4 on every element set it accepts: a state is finite whenever SGP4 says it
// is fine, and an accepted set's own lines parse again to the same set.
#include <cmath>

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
  return 0;
}

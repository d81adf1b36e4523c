// The CCSDS CDM reader, and on what it accepts the covariance checks, the encounter plane and Pc.
#include <stdexcept>

#include "cambench/conjunction/collision_probability.h"
#include "cambench/scenarios/cdm.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cambench;
  Cdm cdm;
  try {
    cdm = parse_cdm(fuzz::as_text(data, size), "fuzz.cdm");
  } catch (const CdmError&) {
    return 0;
  }
  fuzz::require(cdm.objects.size() == 2);
  (void)cdm_covariance_notes(cdm);
  const double hbr_m = cdm.hbr_m().value_or(10.0);
  try {
    const Encounter e = encounter_from_cdm(cdm, hbr_m);
    for (const PcMethod m : {PcMethod::kCircle, PcMethod::kSquareEqualArea, PcMethod::kChan}) {
      const PcResult r = evaluate_pc(m, e);
      // A number, or the reason there is none: never a NaN that claims to be fine.
      fuzz::require((r.status == PcStatus::kInvalid) == !(r.pc >= 0.0 && r.pc <= 1.0));
    }
  } catch (const std::invalid_argument&) {  // no relative velocity, non-finite states
  }
  return 0;
}

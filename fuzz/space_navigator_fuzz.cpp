// The Space Navigator scenario reader and the importer that makes a bank scenario of it.
#include "cambench/scenarios/importers.h"
#include "cambench/scenarios/scenario.h"
#include "cambench/scenarios/space_navigator.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cambench;
  try {
    const SpaceNavigatorFile file = parse_space_navigator(fuzz::as_text(data, size), "fuzz.env");
    const Scenario s = scenario_from_space_navigator(file);
    // What the importer accepts, the bank reader accepts (import once wrote banks that run refused).
    try {
      (void)parse_bank(scenario_to_json_line(s), "imported.jsonl");
    } catch (const BankError&) {
      fuzz::require(false);
    }
  } catch (const SpaceNavigatorError&) {
  }
  return 0;
}

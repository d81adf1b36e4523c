// The bank reader: a line of JSON per scenario. What it accepts must write back to text it reads to
// the same scenarios (bank_text is canonical, so the second text equals the first).
#include "cambench/scenarios/scenario.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cambench;
  std::vector<Scenario> bank;
  try {
    bank = parse_bank(fuzz::as_text(data, size), "fuzz.jsonl");
  } catch (const BankError&) {
    return 0;
  }
  const std::string text = bank_text(bank);
  try {
    fuzz::require(bank_text(parse_bank(text, "written.jsonl")) == text);
  } catch (const BankError&) {
    fuzz::require(false);  // a bank the writer wrote and the reader refuses
  }
  return 0;
}

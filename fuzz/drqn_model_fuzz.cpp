// The DRQN model file reader; a model it accepts must take a step and give finite Q-values.
#include <cmath>
#include <stdexcept>

#include "cambench/drqn/drqn.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cambench;
  try {
    DrqnModel model = DrqnModel::parse(fuzz::as_text(data, size), "fuzz.json");
    const std::vector<float>& q =
        model.step(std::vector<double>(static_cast<std::size_t>(model.input_size()), 0.5));
    for (const float v : q) fuzz::require(std::isfinite(v));
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

// The feature rows of `cambench q-values`, given to a small model made once.
#include <stdexcept>

#include "cambench/drqn/drqn.h"
#include "cambench/drqn/lstm_q_network.h"
#include "cambench/drqn/model_file.h"
#include "cambench/env/environment.h"
#include "fuzz_support.h"

namespace {

cambench::DrqnModel& small_model() {
  using namespace cambench;
  static DrqnModel model = [] {
    const auto p = drqn::LstmQParameters<float>::initial(3, 4, kDiscreteActionCount, 1);
    return DrqnModel::parse(drqn::model_file_text(p, EnvironmentOptions{}, DrqnOptions{}, ""), "small.json");
  }();
  return model;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cambench;
  DrqnModel& model = small_model();
  model.reset_state();
  try {
    (void)drqn::q_values_csv(model, fuzz::as_text(data, size), "fuzz.csv");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

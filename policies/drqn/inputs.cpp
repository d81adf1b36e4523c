#include "inputs.h"

#include "cambench/env/environment.h"

namespace cambench::drqn {

void append_previous_action(int previous, std::vector<double>* input) {
  if (previous < 0) {
    input->insert(input->end(), kPreviousActionInputs, 0.0);
    return;
  }
  const Action a = discrete_action(previous);
  for (int k = 0; k < 3; ++k) input->push_back(a.dv_mps[k] / 0.1);
  input->push_back(a.wait_s / 86400.0 / 0.1);
  input->push_back(1.0);
}

}  // namespace cambench::drqn

// Test helper for torch_cross_check.py: one learning step's loss and gradients for a batch described
// in JSON, printed as a model file whose state_dict holds the gradients (PyTorch layout) and whose
// "training" field holds the loss.
//
//   cambench_drqn_torch_check ONLINE.json TARGET.json BATCH.json
//
// BATCH.json: {"batch": B, "steps": T, "inputs": [[...I...] x ((T+1) B)], "actions", "rewards",
// "terminal", "valid": [T B each], "gamma", "huber", "double_dqn"}; column t * B + b.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // Eigen's AVX-512 code, see lstm_q_network.cpp
#endif

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cambench/drqn/model_file.h"
#include "cambench/drqn/td_learning.h"

int main(int argc, char** argv) {
  using namespace cambench;
  using namespace cambench::drqn;
  if (argc != 4) {
    std::cerr << "usage: cambench_drqn_torch_check ONLINE.json TARGET.json BATCH.json\n";
    return 2;
  }
  try {
    const LstmQParameters<float> online = read_model_parameters(argv[1]);
    const LstmQParameters<float> target = read_model_parameters(argv[2]);
    std::ifstream in(argv[3]);
    const nlohmann::json j = nlohmann::json::parse(in);
    SequenceBatch<float> b;
    b.batch = j.at("batch").get<int>();
    b.steps = j.at("steps").get<int>();
    b.initial = LstmState<float>::zeros(online.hidden_size(), b.batch);
    const auto& inputs = j.at("inputs");
    b.inputs = MatrixX<float>(online.input_size(), static_cast<Eigen::Index>(inputs.size()));
    for (std::size_t c = 0; c < inputs.size(); ++c)
      for (int r = 0; r < online.input_size(); ++r)
        b.inputs(r, static_cast<Eigen::Index>(c)) = inputs[c][static_cast<std::size_t>(r)].get<float>();
    b.actions = j.at("actions").get<std::vector<int>>();
    b.rewards = j.at("rewards").get<std::vector<float>>();
    for (int v : j.at("terminal").get<std::vector<int>>()) b.terminal.push_back(static_cast<char>(v));
    for (int v : j.at("valid").get<std::vector<int>>()) b.valid.push_back(static_cast<char>(v));
    TdOptions td;
    td.gamma = j.at("gamma").get<double>();
    td.huber_delta = j.at("huber").get<double>();
    td.double_dqn = j.at("double_dqn").get<bool>();
    LstmQParameters<float> grads =
        LstmQParameters<float>::zeros(online.input_size(), online.hidden_size(), online.action_count());
    const TdResult r = td_loss_and_gradient(online, target, b, td, &grads);
    nlohmann::json training{{"loss", r.loss}, {"transitions", r.transitions}};
    std::cout << model_file_text(grads, EnvironmentOptions{}, DrqnOptions{}, training.dump());
  } catch (const std::exception& e) {
    std::cerr << "cambench_drqn_torch_check: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

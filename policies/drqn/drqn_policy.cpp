// The policy drqn(model=FILE) (design §15): a trained model acting greedily on the learning features.
#include <stdexcept>

#include "cambench/drqn/drqn.h"
#include "cambench/env/discrete_actions.h"
#include "inputs.h"

namespace cambench {

namespace {

class DrqnPolicy final : public Policy {
 public:
  DrqnPolicy(DrqnModel model, std::string path) : model_(std::move(model)), path_(std::move(path)) {}
  ObservationNeeds needs() const override {
    ObservationNeeds n;
    n.features = true;
    return n;
  }
  void reset(const EpisodeInfo& info) override {
    if (info.environment) {
      const std::string mismatch = model_.feature_mismatch(*info.environment);
      if (!mismatch.empty())
        throw std::invalid_argument("drqn: model " + path_ + " was trained on other features: " + mismatch);
    }
    const int extra = model_.previous_action_input() ? drqn::kPreviousActionInputs : 0;
    if (info.feature_count + extra != model_.input_size()) {
      throw std::invalid_argument("drqn: model " + path_ + " takes " +
                                  std::to_string(model_.input_size() - extra) +
                                  " features, this environment gives " + std::to_string(info.feature_count));
    }
    model_.reset_state();
    previous_ = -1;
  }
  Action act(const Observation& observation) override {
    input_ = observation.features;
    if (model_.previous_action_input()) drqn::append_previous_action(previous_, &input_);
    const std::vector<float>& q = model_.step(input_);
    previous_ = feasible_argmax(q.data(), observation.fuel_left_mps, model_.actions());
    return discrete_action(previous_);
  }

 private:
  DrqnModel model_;
  std::string path_;
  std::vector<double> input_;
  int previous_ = -1;
};

}  // namespace

std::unique_ptr<Policy> drqn_greedy_policy(DrqnModel model, std::string label) {
  return std::make_unique<DrqnPolicy>(std::move(model), std::move(label));
}

PolicyInfo drqn_policy_info() {
  std::vector<PolicyParameter> parameters{{"model", PolicyParameter::Type::kFile, "",
                                           "trained model file (cambench train); evaluation is greedy"}};
  for (PolicyParameter& p : DrqnOptions::parameters()) parameters.push_back(std::move(p));
  PolicyInfo info{
      "drqn", "LSTM Q-network over the 625 discrete actions (the paper's DRQN); greedy with a trained model",
      std::move(parameters), [](const PolicyConfig& c) -> std::unique_ptr<Policy> {
        const std::string path = c.file("model");
        if (path.empty()) {
          throw std::invalid_argument(
              "drqn: parameter 'model' is needed to run (a file written by cambench train)");
        }
        for (const auto& [key, value] : c.spec().params) {
          if (key != "model") {
            throw std::invalid_argument("drqn: parameter '" + key +
                                        "' is for training; a model's own are in its file");
          }
        }
        return drqn_greedy_policy(DrqnModel::load(path), path);
      }};
  info.describe = [](const PolicyConfig& c) -> std::string {
    // The model as the spec names it (the same text wherever the run's folder is), with its contents' hash.
    const std::string& named = c.string("model");
    if (named.empty()) return {};
    return "model " + named + " (fnv1a64 " + DrqnModel::load(c.file("model")).file_hash() +
           "), greedy: epsilon 0";
  };
  return info;
}

}  // namespace cambench

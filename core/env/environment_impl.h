// The environment's state, private to core: environment.cpp runs episodes on it,
// observation_model.cpp makes what the policy sees, environment_scoring.cpp scores what passes.
#pragma once

#include <memory>
#include <vector>

#include "cambench/astro/propagator.h"
#include "cambench/conjunction/linearized_prediction.h"
#include "cambench/env/environment.h"

namespace cambench {

struct Environment::Impl {
  EnvironmentOptions options;
  Scenario scenario;
  std::unique_ptr<ConjunctionPredictor> predictor;
  // The features' fast predictions, anchored on the first call of an episode (features are
  // computed from a const Environment, and only for policies that ask).
  mutable std::unique_ptr<LinearizedConjunctionPredictor> linearized;
  std::unique_ptr<Propagator> truth;
  std::unique_ptr<Propagator> reference;  // the protected object without burns, from the first burn on
  std::uint64_t seed = 0;
  std::vector<double> nominal_tca_s;  // per debris
  std::vector<Vec6> bias;             // per debris, RTN: position then velocity
  std::vector<double> hbr_m;          // per debris
  Observation observation;
  EpisodeOutcome outcome;
  RewardValues values{};
  ShapedReward shaped;
  double end_s = 0.0;
  double fuel_left_mps = 0.0;
  bool done = true;
  bool started = false;

  PropagatorOptions propagator_options(double rtol) const;

  // The observation model (observation_model.cpp).
  double bias_scale(int debris, double t_s) const;
  void draw_biases();
  void observe(int decision);

  // Scoring (environment_scoring.cpp).
  void find_nominal_tcas();
  void score(const std::vector<ClosestApproach>& approaches);
  void update_deviations(Propagator::Landing landing);
};

}  // namespace cambench

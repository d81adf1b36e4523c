// The policy interface (design §13): what a policy is told at the start of an episode, what it sees at
// each decision, and what it answers. A policy never sees the truth unless it asks for it (an
// `info=truth` oracle, for calibration only).
#pragma once

#include <cstdint>
#include <string>

#include "cambench/env/environment.h"

namespace cambench {

// What the environment fills in beyond the plain observation, on request (each costs time).
struct ObservationNeeds {
  bool predictions = false;  // Observation::predictions (a propagation of the observed states)
  bool features = false;     // Observation::features (design §9 `obs=relative|raw`; implies predictions)
  // An oracle (`info=truth`, for calibration only; labelled in every output): the observation's
  // states are the true ones, noise-free, and Observation::truth is filled.
  bool truth = false;
};

// Known before the first decision. Pointers stay valid for the episode.
struct EpisodeInfo {
  std::string scenario_id;
  double duration_s = 0.0;
  int n_debris = 0;
  double fuel_budget_mps = 0.0;
  std::uint64_t seed = 0;  // the policy's own random stream for this (scenario, seed), whatever the policy
  const EnvironmentOptions* environment = nullptr;  // dv frame, base step, thresholds, Pc method
  const ConjunctionPredictor* predictor = nullptr;  // the encounters ahead from observed states
  int feature_count = 0;                            // length of Observation::features when requested
};

class Policy {
 public:
  virtual ~Policy() = default;
  virtual ObservationNeeds needs() const { return {}; }
  virtual void reset(const EpisodeInfo& info) = 0;
  virtual Action act(const Observation& observation) = 0;
};

}  // namespace cambench

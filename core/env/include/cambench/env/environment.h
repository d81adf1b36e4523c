// The CAM episode as a POMDP (design §9): truth propagation with the scenario's dynamics, closest
// approaches scored as they pass, a noisy observation model, discrete or continuous actions and
// Space Navigator's reward (design §8) shaped per step.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cambench/base/types.h"
#include "cambench/conjunction/conjunction_prediction.h"
#include "cambench/env/reward.h"
#include "cambench/env/scenario.h"

namespace cambench {

// The shortest positive wait an action may ask for (Environment::step refuses a shorter one).
inline constexpr double kMinWaitS = 1.0;

// What to do at a decision: a burn now, then how long until the next decision.
struct Action {
  Vec3 dv_mps = Vec3::Zero();  // in the environment's dv frame (RTN of the protected object by default)
  // >= kMinWaitS: wait this long; 0: one base step; < 0: no further decisions (coast to the end).
  double wait_s = 0.0;
};

// The paper's discrete grid: {0, 0.01, 0.05, 0.1, -0.05} for each of dv_R, dv_T, dv_N (m/s) and the
// wait (days); index = ((iR * 5 + iT) * 5 + iN) * 5 + iWait.
inline constexpr int kDiscreteActionCount = 625;
inline constexpr std::array<double, 5> kDiscreteActionValues{0.0, 0.01, 0.05, 0.1, -0.05};
// Throws std::out_of_range outside [0, 625).
Action discrete_action(int index);

struct EnvironmentOptions {
  enum class DvFrame { kRtn, kInertial };
  enum class FeatureSet { kRelative, kRaw };

  std::string preset = "paper";  // where these options started (recorded in provenance)
  DvFrame dv_frame = DvFrame::kRtn;
  PcModel pc;         // the reward's Pc method (truth) and the predictor's
  bool noise = true;  // false: the fully observed MDP
  // Epistemic bias b ~ N(0, S_epi) per debris and episode, aleatory noise e_t ~ N(0, S_ale) per
  // observation; sigmas along the debris' R, T, N.
  Vec3 bias_position_sigma_m{100.0, 500.0, 100.0};
  Vec3 bias_velocity_sigma_mps{0.1, 0.5, 0.1};
  Vec3 noise_position_sigma_m{10.0, 30.0, 10.0};
  Vec3 noise_velocity_sigma_mps{0.01, 0.03, 0.01};
  double f_min = 0.1;                 // the bias never shrinks below this fraction
  double own_position_sigma_m = 1.0;  // the protected object's white noise (per axis)
  double own_velocity_sigma_mps = 0.001;
  double base_step_s = 86.4;             // wait 0 = one base step
  double screening_distance_m = 2000.0;  // closest approaches farther than this carry no Pc
  double end_margin_s = 600.0;           // encounters just after the window's end still count
  FeatureSet features = FeatureSet::kRelative;
  int feature_slots = 3;  // debris slots of the relative features (most dangerous first)
  // The relative features' element deviations are |value| / threshold, clipped at this. 10 (1 km of
  // semi-major axis) is below what the policy's own burns reach (10 m/s along-track: about 19 km).
  double deviation_clip = 10.0;
  RewardThresholds thresholds;
  // Reward lost per burn made, whatever its size (0: the paper's reward). In the paper's reward a
  // 0.01 m/s radial burn costs about 1e-3, so "burn a little, always" is nearly free; a cost per
  // burn (an operator's cost of a manoeuvre) makes not burning worth something. 1 equals a Pc at
  // its threshold.
  double burn_cost = 0.0;
  // The decisions of an episode. 0: as many as the policy's waits make; N: after the N-th the episode
  // coasts to the window's end whatever the wait (1: the one-decision task of docs/drqn.md).
  int max_decisions = 0;
  // Unset: the first decision is at t = 0. Set: the episode coasts (observed by no one) to this long
  // before the earliest nominal TCA, and decides first there (at t = 0 when that is earlier, one base
  // step before the end at the latest).
  std::optional<double> first_decision_lead_s;
  double rtol = 1e-12;            // truth propagation
  double prediction_rtol = 1e-9;  // the policies' ConjunctionPredictor
  // How point-mass (two-body) scenarios move, the truth and the predictions alike: kAutomatic in
  // closed form (exact; `two_body=closed-form`), kNumerical by CVODE at the tolerances above
  // (`two_body=cvode`, to measure it). Other force models always go through CVODE.
  PropagatorOptions::Method two_body = PropagatorOptions::Method::kAutomatic;
  // How the learning features predict the encounters ahead (Environment::feature_predictions).
  // kExact (`features=exact`, the default): integrated from every observation, as the planners'
  // predict(). kFast (`features=fast`): linearised about references integrated from observations
  // and kept while the observations stay near them (LinearizedConjunctionPredictor): closer to a
  // tight integration than kExact at its default tolerance (Pc within 1 %, the miss within 15 % of
  // the encounter plane's smallest sigma), at a half to a fourteenth of its cost (docs/environment.md).
  enum class FeaturePrediction { kExact, kFast };
  FeaturePrediction feature_prediction = FeaturePrediction::kExact;

  // "space-navigator" or "paper"; throws std::invalid_argument listing the valid ones.
  static EnvironmentOptions preset_by_name(std::string_view name);
  static std::vector<std::string> preset_names();
  // key=value overrides (`--env`); throws std::invalid_argument naming the key (and listing the valid
  // keys when it is unknown) or the value.
  void set(std::string_view key, std::string_view value);
  static std::vector<std::string> keys();
  // Every key with its current value in set()'s syntax, in keys() order (for provenance).
  std::vector<std::pair<std::string, std::string>> key_values() const;
  bool IsValid(std::string* error) const;

  // The covariances the observer reports (design §9), defined once for the observation, the
  // episode's scoring and the planners that judge what the episode will score.
  // A debris' variances along its own R, T, N (position, then velocity) at bias scale f (1 at the
  // start, f_min from its nominal TCA on): (f S_epi)^2 + S_ale; with chen-bai the position part is
  // the method's fixed sigmas.
  Vec6 reported_debris_variances_rtn(double bias_scale) const;
  // The protected object's (position, then velocity): its own white noise, the same along any axes;
  // with chen-bai the position part is the method's fixed sigmas, along its R, T, N.
  Vec6 reported_protected_variances_rtn() const;
  // The protected object's as an inertial 6x6 covariance about the given (true) state.
  Mat6 reported_protected_covariance(const CartesianState& protected_object) const;
  // The position covariances (inertial) an encounter is scored with at its TCA: the debris' at
  // bias scale f_min and the protected object's, about the states at TCA.
  struct TcaCovariances {
    Mat3 protected_m2 = Mat3::Zero();
    Mat3 debris_m2 = Mat3::Zero();
  };
  TcaCovariances covariances_at_tca(const CartesianState& protected_at_tca,
                                    const CartesianState& debris_at_tca) const;
};

struct Observation {
  ObservedObject protected_object;
  double time_s = 0.0;
  double end_s = 0.0;
  int decision = 0;  // 0 at the first decision
  std::vector<ObservedObject> debris;
  std::vector<double> hbr_m;  // combined hard-body radius with each debris
  double fuel_left_mps = 0.0;
  double fuel_budget_mps = 0.0;
  // The protected object's element deviations from its unmaneuvered orbit now (the operator knows
  // its own burns), and the fuel used: reward component values except Pc.
  RewardValues known_values{};
  // Filled only for policies that ask: the encounters ahead predicted from this observation
  // (Environment::predict), and the learning features made from them (Environment::features).
  std::vector<PredictedConjunction> predictions;
  std::vector<double> features;
  // Filled only for an `info=truth` oracle: the true states, protected first.
  std::optional<std::vector<CartesianState>> truth;
};

// A closest approach of the truth, scored.
struct ScoredConjunction {
  int debris = -1;
  double tca_s = 0.0;
  double miss_m = 0.0;
  double pc = 0.0;  // 0 beyond the screening distance
  PcStatus status = PcStatus::kOk;
  // The true states at TCA and the combined position covariance the Pc uses (inertial), for plots
  // of the encounter plane.
  CartesianState protected_at_tca;
  CartesianState debris_at_tca;
  Mat3 covariance_m2 = Mat3::Zero();
  double hbr_m = 0.0;
};

struct EpisodeOutcome {
  double pc_total = 0.0;
  double min_miss_m = 0.0;  // over every closest approach; NaN when there was none
  bool collision = false;   // some true miss below the hard-body radius
  double dv_mps = 0.0;
  int n_burns = 0;
  int n_decisions = 0;
  int infeasible_actions = 0;
  RewardValues values{};
  RewardBreakdown reward;                       // total includes burn_cost x n_burns
  double shaped_return = 0.0;                   // sum of the step rewards (= reward.total up to rounding)
  std::vector<ScoredConjunction> conjunctions;  // those within the screening distance (they carry Pc)
  std::vector<ScoredConjunction> closest_approaches;  // every closest approach of the truth
};

struct StepResult {
  double reward = 0.0;
  bool done = false;
  bool burned = false;
  bool infeasible = false;  // the burn exceeded the fuel left and was not made
};

// The predictions in the order of the features' slots: found first, then higher Pc, then smaller
// miss, then debris order.
std::vector<PredictedConjunction> most_dangerous_first(std::vector<PredictedConjunction> predictions);

class Environment {
 public:
  // Throws std::invalid_argument when the options are not valid.
  explicit Environment(EnvironmentOptions options);
  ~Environment();
  Environment(Environment&&) noexcept;
  Environment& operator=(Environment&&) noexcept;

  // Starts an episode. The observation noise is a function of episode_seed only, so policies run with
  // the same seed see the same noise (common random numbers). Throws std::invalid_argument for a
  // scenario the environment cannot run, PropagationError when integration fails.
  void reset(const Scenario& scenario, std::uint64_t episode_seed);
  // The observation of the current decision; after the last step, that of the window's end (plus
  // the screening margin), for learners that bootstrap there.
  const Observation& observation() const;
  // Throws std::invalid_argument for an action no episode takes (not finite, or a positive wait
  // under kMinWaitS) and std::logic_error after the episode ended.
  StepResult step(const Action& action);
  // step()'s check of the action alone, for callers that check a batch before stepping any of it.
  static void check_action(const Action& action);
  bool done() const;
  // After the last step; throws std::logic_error before.
  const EpisodeOutcome& outcome() const;

  // The closest approach ahead of each debris, predicted from the observation's states and
  // covariances by predictor().
  std::vector<PredictedConjunction> predict(const Observation& observation) const;
  // The predictions the learning features are made from: predict()'s, or with `features=fast` the
  // same encounters linearised about references integrated from an earlier observation of the
  // episode, anchored again where an object has moved too far from its reference (the observation
  // bias drifting, a burn). predict()'s where the fast one does not apply: point-mass scenarios in
  // closed form, horizons beyond its span. The references are kept in the environment: like step(),
  // not to be called on one environment from two threads at once.
  std::vector<PredictedConjunction> feature_predictions(const Observation& observation) const;
  // The references feature_predictions() has integrated this episode (0 unless `features=fast`).
  int feature_anchors() const;
  // The learning features of design §9 for an observation of this episode (`obs=relative` or `raw`);
  // uses observation.predictions when present, feature_predictions() otherwise.
  std::vector<double> features(const Observation& observation) const;
  int feature_count() const;
  // Where every feature lies, low[k] <= features[k] <= high[k], for scenarios whose windows are at
  // least `shortest_window_s` long (the elapsed fraction reaches 1 + end_margin_s / window at the
  // observation after the last step): the clips of design §9, for an observation space.
  struct FeatureBounds {
    std::vector<double> low, high;
  };
  FeatureBounds feature_bounds(double shortest_window_s) const;
  // The true states now, protected first (for info=truth oracles and tests).
  std::vector<CartesianState> truth() const;

  const EnvironmentOptions& options() const;
  const ConjunctionPredictor& predictor() const;  // valid after reset
  const Scenario& scenario() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The Environment's force model for a scenario: its spec with its constants and mu.
ForceModel scenario_force_model(const Scenario& scenario);

}  // namespace cambench

// How an episode scores an encounter (PcModel: a design §7 method with its covariance convention) and
// how a policy predicts the encounters ahead from what it observes (ConjunctionPredictor).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cambench/astro/force_model.h"
#include "cambench/astro/propagator.h"
#include "cambench/base/types.h"
#include "cambench/conjunction/collision_probability.h"

namespace cambench {

// The Pc of one encounter from the two states at TCA. `chen-bai` uses fixed per-object sigmas (Space
// Navigator's); the other methods use the position blocks of the covariances given (inertial).
struct PcModel {
  PcMethod method = PcMethod::kCircle;           // any but monte-carlo (usable_in_episodes)
  Vec3 sigma_protected_ntw_m{50.0, 50.0, 50.0};  // chen-bai only
  Vec3 sigma_debris_ntw_m{300.0, 300.0, 300.0};

  bool IsValid(std::string* error) const;

  // hbr_m is the combined hard-body radius; chen-bai uses the radii (their sum is Space Navigator's R).
  PcResult evaluate(const CartesianState& primary, const Mat3& cov_primary_m2, double radius_primary_m,
                    const CartesianState& secondary, const Mat3& cov_secondary_m2, double radius_secondary_m,
                    double hbr_m) const;
};

// A predicted encounter of the protected object with one debris, if nothing changes from now on.
struct PredictedConjunction {
  int debris = -1;     // index among the debris (0-based, objects[debris + 1])
  bool found = false;  // false: no closest approach ahead before the window's end (+ margin)
  double tca_s = 0.0;  // scenario time
  double miss_m = 0.0;
  Vec3 miss_rtn_m = Vec3::Zero();  // debris minus protected, protected RTN at TCA
  Vec3 relative_velocity_rtn_mps = Vec3::Zero();
  double pc = 0.0;  // 0 beyond the screening distance, as in the truth's scoring
  PcStatus pc_status = PcStatus::kOk;
  // What the Pc was computed from, for planners that move the encounter (STM, bench/policies).
  CartesianState protected_at_tca;
  CartesianState debris_at_tca;
  Mat3 cov_protected_m2 = Mat3::Zero();  // inertial position blocks, as reported
  Mat3 cov_debris_m2 = Mat3::Zero();
  double radius_protected_m = 0.0;
  double radius_debris_m = 0.0;
  double hbr_m = 0.0;
};

// The miss vector (secondary minus primary) normal to their relative velocity: the closest approach
// of linear relative motion, for states near TCA (the whole separation when they move together).
Vec3 miss_normal_to_relative_velocity(const CartesianState& primary, const CartesianState& secondary);

// An object as an observer reports it: the estimated state, the covariance of its error and the
// radius. The predictor needs nothing else of an observation.
struct ObservedObject {
  Mat6 covariance = Mat6::Zero();  // inertial position/velocity covariance of the estimate's error
  CartesianState state;
  double radius_m = 0.0;
};

// Propagates observed states with the scenario's dynamics (at a looser tolerance than the truth) and
// scores the closest approach ahead of each debris with the covariances the observation reports.
class ConjunctionPredictor {
 public:
  ConjunctionPredictor(ForceModel model, PropagatorOptions options, PcModel pc_model, double end_s,
                       double end_margin_s, double screening_distance_m);
  // One entry per debris, in debris order. Each object's reported 6x6 covariance is carried to the
  // TCA with the two-body state-transition matrix (kepler_stm), so that the Pc is that of what is
  // known now; with `chen-bai` the fixed sigmas are used as they are.
  std::vector<PredictedConjunction> predict(double time_s, const ObservedObject& protected_object,
                                            const std::vector<ObservedObject>& debris,
                                            const std::vector<double>& hbr_m) const;
  // What predict() adds to a closest approach found (debris, found, tca_s, miss_m and the states at
  // TCA set): the RTN miss and relative velocity, the covariances carried from time_s, the radii and Pc.
  void describe_encounter(double time_s, const ObservedObject& protected_object, const ObservedObject& debris,
                          double hbr_m, PredictedConjunction* p) const;
  const ForceModel& force_model() const { return model_; }
  const PcModel& pc_model() const { return pc_model_; }
  const PropagatorOptions& propagator_options() const { return options_; }
  double horizon_s() const { return end_s_ + end_margin_s_; }  // the window's end plus the margin
  // The Pc of an encounter as predicted (0 beyond the screening distance); states need not be exactly
  // at TCA: the miss is taken normal to the relative velocity.
  double score(const CartesianState& primary, const Mat3& cov_primary_m2, double radius_primary_m,
               const CartesianState& secondary, const Mat3& cov_secondary_m2, double radius_secondary_m,
               double hbr_m, PcStatus* status = nullptr) const;

 private:
  // The object's reported covariance carried dt ahead (position block, inertial).
  Mat3 covariance_at(const ObservedObject& object, double dt_s) const;
  ForceModel model_;
  PropagatorOptions options_;
  PcModel pc_model_;
  double end_s_;
  double end_margin_s_;
  double screening_distance_m_;
};

}  // namespace cambench

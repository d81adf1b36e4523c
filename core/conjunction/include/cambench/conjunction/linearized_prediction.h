// Predictions of the encounters ahead for learning policies without integrating from every
// observation. Each object's trajectory and its state-transition matrix are integrated once from a
// reference state (an anchor: the environment uses an observed state), and an observed state near the
// reference is predicted as the reference plus the STM times its deviation, read curvilinearly. The
// closest approaches are then the roots of dr.dv of those predictions near the references' own closest
// approaches, and each is scored as ConjunctionPredictor scores one (the same covariances, the same Pc).
// Accuracy and cost: docs/environment.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cambench/astro/force_model.h"
#include "cambench/astro/propagator.h"
#include "cambench/base/types.h"
#include "cambench/conjunction/conjunction_prediction.h"

namespace cambench {

struct LinearizationOptions {
  // The reference is kept on a grid of this spacing: positions and velocities by quintic Hermite
  // interpolation (with accelerations and jerks: within millimetres of a second integration in LEO,
  // ReferenceTrajectoryTest), the STM by cubic.
  double grid_spacing_s = 120.0;
  // An observed state farther than this from its reference is not predicted from it (the error of
  // the linearisation grows with the square of the deviation): the object is anchored again.
  double max_position_deviation_m = 2000.0;
  double max_velocity_deviation_mps = 0.2;
  // A reference spans at most this long (its grid is about 0.5 MB an object and day): beyond, the
  // prediction is integrated as ConjunctionPredictor does it.
  double max_span_s = 3.0 * 86400.0;

  bool IsValid(std::string* error) const;
};

// One object's trajectory and state-transition matrix d x(t) / d x(t0), integrated by CVODE with its
// variational equations and kept on a uniform grid from t0 to at least the end given.
class ReferenceTrajectory {
 public:
  // Throws PropagationError when the integration fails, std::invalid_argument for a bad span.
  ReferenceTrajectory(const ForceModel& model, PropagatorOptions options, double t0_s,
                      const CartesianState& state, double end_s, double spacing_s);

  double start_s() const { return start_s_; }
  double end_s() const { return start_s_ + spacing_s_ * static_cast<double>(nodes_.size() - 1); }
  bool spans(double t_s) const { return t_s >= start_s() && t_s <= end_s(); }
  // The reference state at t (within the span).
  CartesianState state_at(double t_s) const;
  // A state near the reference at some time, as the linear prediction carries it.
  struct Deviation {
    double time_s = 0.0;
    Vec6 at_start = Vec6::Zero();           // the deviation at t0 that the STM carries to `state - reference`
    double mean_motion_excess_radps = 0.0;  // two-body mean motion beyond its linear change
  };
  Deviation deviation(double t_s, const CartesianState& state, double mu_m3ps2) const;
  // The state a deviation becomes at t (the reference's STM image of it, read curvilinearly), and the
  // reference's acceleration there.
  void predict(double t_s, const Deviation& deviation, CartesianState* state, Vec3* acceleration_mps2) const;

 private:
  struct Node {
    Vec6 state;       // position, velocity
    Vec6 derivative;  // velocity, acceleration
    Vec3 jerk_mps3;
    Mat6 stm;
    Mat6 stm_derivative;  // A(t) STM, A the Jacobian of the dynamics
  };
  // The grid interval holding t and the position in it, s in [0, 1].
  std::size_t interval(double t_s, double* s) const;
  double start_s_ = 0.0;
  double spacing_s_ = 0.0;
  std::vector<Node> nodes_;
};

// The closest approach ahead of each debris, as ConjunctionPredictor::predict finds it, from references
// anchored beforehand. Object 0 is the protected object, object k + 1 debris k.
class LinearizedConjunctionPredictor {
 public:
  // `exact` gives the dynamics, the horizon, the covariances and the Pc; it must outlive this.
  LinearizedConjunctionPredictor(const ConjunctionPredictor& exact, int debris_count,
                                 LinearizationOptions options = {});

  // (Re)starts an object's reference from a state at a time (the reference ends at the horizon).
  // Throws PropagationError when its integration fails.
  void anchor(int object, double time_s, const CartesianState& state);
  // Whether the object's reference holds time_s and the state is within the deviation bounds of it.
  bool covers(int object, double time_s, const CartesianState& state) const;
  // Whether an anchor at time_s could span the horizon (LinearizationOptions::max_span_s).
  bool can_anchor(double time_s) const;

  // One entry per debris, like ConjunctionPredictor::predict. Throws std::logic_error unless every
  // object covers its observed state.
  std::vector<PredictedConjunction> predict(double time_s, const ObservedObject& protected_object,
                                            const std::vector<ObservedObject>& debris,
                                            const std::vector<double>& hbr_m) const;

  const LinearizationOptions& options() const { return options_; }
  int anchors_made() const { return anchors_made_; }

 private:
  // The reference's closest approaches of debris k (roots of dr.dv crossing upwards).
  void find_reference_approaches(int debris);
  const ConjunctionPredictor& exact_;
  LinearizationOptions options_;
  std::vector<std::optional<ReferenceTrajectory>> references_;
  std::vector<std::vector<double>> reference_tca_s_;  // per debris
  int anchors_made_ = 0;
};

}  // namespace cambench

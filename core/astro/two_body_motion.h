// The analytic Propagator's motion (private to core): every object on its KeplerOrbit, closest
// approaches and surface impacts found as roots of the same switching functions CVODE's root finder
// watches, sampled along the way and refined by bracketed Newton iterations.
#pragma once

#include <vector>

#include "cambench/astro/kepler.h"
#include "cambench/astro/propagator.h"

namespace cambench::detail {

class TwoBodyMotion {
 public:
  // Throws std::invalid_argument when a state is not a closed orbit.
  TwoBodyMotion(const std::vector<CartesianState>& states, double t_s, double mu_m3ps2,
                double surface_radius_m, bool detect_surface_impact);

  // Moves every object to t_out_s, returning the closest approaches of `primary` (none when -1) passed
  // on the way in time order; throws PropagationError when an object reaches the surface or more than
  // max_samples samples would be needed.
  std::vector<ClosestApproach> advance(double t_out_s, int primary, long max_samples);
  // A burn now: the object's orbit starts again from its new state.
  void apply_burn(int object, const Vec3& dv_inertial_mps);

  const std::vector<CartesianState>& states() const { return states_; }
  long samples() const { return samples_; }
  long evaluations() const { return evaluations_; }

 private:
  struct Anchored {
    KeplerOrbit orbit;
    double t0_s;
    bool can_reach_surface;  // its perigee is not above the surface
  };
  // The values of the switching functions and their time derivatives at one epoch.
  struct Sample {
    double t_s;
    std::vector<CartesianState> states;
    std::vector<double> g, g_dot;
  };

  Anchored anchored(const KeplerOrbit& orbit, double t0_s) const;  // an orbit starting at t0_s
  CartesianState state_at(int object, double t_s) const;
  Sample sample_at(double t_s, int primary) const;
  int switching_count(int primary) const;
  // Function i at t: its value and derivative from the two states it depends on.
  void switching(int i, int primary, const std::vector<CartesianState>& states, double* g,
                 double* g_dot) const;
  bool watched(int i, int primary) const;  // whether function i can have a root worth reporting
  double refine(int i, int primary, double t_a, double g_a, double t_b, double g_b) const;
  void scan(const Sample& a, const Sample& b, int primary, int depth,
            std::vector<std::pair<double, int>>* roots);
  double sample_interval_s(const std::vector<CartesianState>& states) const;

  std::vector<Anchored> objects_;
  std::vector<CartesianState> states_;
  double t_s_;
  double mu_m3ps2_;
  double surface_radius_m_;
  bool detect_surface_impact_;
  long samples_ = 0;
  mutable long evaluations_ = 0;
};

}  // namespace cambench::detail

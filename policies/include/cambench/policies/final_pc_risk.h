// What the observation's error does to the Pc an episode will score (docs/policies.md, "Belief"): the
// truth at TCA lies around the predicted encounter with the covariance the observation reports
// (carried to TCA), and the episode scores it with the smaller covariance reported at TCA. A plan
// whose predicted Pc is low can therefore still end far above the threshold: most often early, when
// the reported covariance is wide and dilutes the predicted Pc (or puts the predicted miss beyond the
// screening distance, where the predicted Pc is 0). FinalPcRisk gives the distribution of that final
// Pc: the probability of exceeding a level is the mass of the error's Gaussian inside the region of
// the encounter plane where the final Pc would exceed it.
#pragma once

#include <vector>

#include "cambench/conjunction/conjunction_prediction.h"
#include "cambench/env/environment.h"

namespace cambench {

// P(|u| <= 1) for u ~ N(mean, diag(sigma^2)): what FinalPcRisk evaluates for each level, by a
// quadrature over the angle about the mean (the radial part is closed-form).
double gaussian_mass_in_unit_disk(const Eigen::Vector2d& mean, const Eigen::Vector2d& sigma);

class FinalPcRisk {
 public:
  // `conjunction`: one predicted encounter (its states at TCA and reported covariances, inertial);
  // `environment`: the observation model (noise, sigmas, f_min) and the reward's Pc method;
  // `threshold`: the Pc threshold t the expectations are taken against; levels t, sqrt(10) t, 10 t,
  // ... up to the final Pc of a direct hit. Inactive (everything 0) when the observation is exact
  // (noise=off), when even a direct hit would score at most t, or when there is no relative velocity.
  FinalPcRisk(const PredictedConjunction& conjunction, const EnvironmentOptions& environment,
              double threshold);

  bool active() const { return active_; }
  // P(final Pc > level k) when the protected object's position at TCA is moved by `shift_m`
  // (inertial) from the predicted one (a burn's effect; the encounter plane's axes are kept).
  double exceedance(const Vec3& shift_m = Vec3::Zero(), int level = 0) const;
  // E[max(0, final Pc - t)] / t: the expected excess over the threshold, in multiples of it (the
  // reward charges 9 per multiple), the tail between levels taken as a power law.
  double expected_excess(const Vec3& shift_m = Vec3::Zero()) const;

  // The levels past the first are found when first asked for (an encounter whose chance of
  // exceeding the threshold is negligible never needs them); the values are the same either way,
  // but a const FinalPcRisk is therefore not safe to share between threads.
  int level_count() const;
  double level(int k) const { return level_at(k).pc; }
  double direct_hit_pc() const { return direct_hit_pc_; }
  // The region where the final Pc exceeds level k, taken as an ellipse of the encounter plane
  // (semi-axes along the final covariance's principal axes, found on the reward's own Pc method).
  const Eigen::Vector2d& danger_semi_axes_m(int k = 0) const { return level_at(k).semi_axes_m; }

 private:
  struct Level {
    double pc = 0.0;
    Eigen::Vector2d semi_axes_m = Eigen::Vector2d::Zero();
    Eigen::Matrix2d to_unit_disk;   // plane -> the danger ellipse as the unit disk
    Eigen::Matrix2d error_in_disk;  // the error covariance in those coordinates
    Eigen::Matrix2d to_error_axes;  // those coordinates -> the error's principal axes
    Eigen::Vector2d error_sigma = Eigen::Vector2d::Zero();
  };
  // Whether level k exists, finding the levels up to it if they are not yet found.
  bool has_level(int k) const;
  const Level& level_at(int k) const;
  // Finds the next level; false when there is none (the last one found reaches the direct hit's Pc).
  bool add_level() const;
  // The final Pc with the debris at distance r_m from the protected object along principal axis
  // `axis` of the final covariance (normal to the relative velocity, so the states are at TCA).
  double final_pc(int axis, double r_m) const;

  bool active_ = false;
  double threshold_ = 0.0;
  double direct_hit_pc_ = 0.0;
  Eigen::Matrix<double, 2, 3> plane_axes_;   // inertial -> encounter plane (x, y)
  Vec3 relative_position_m_ = Vec3::Zero();  // debris minus protected, at TCA as predicted
  // What the levels are found from: the encounter, what the episode will score it with, and the
  // error's covariance in the plane.
  PcModel pc_model_;
  CartesianState protected_at_tca_, debris_at_tca_;
  double radius_protected_m_ = 0.0, radius_debris_m_ = 0.0, hbr_m_ = 0.0;
  Mat3 final_protected_m2_ = Mat3::Zero(), final_debris_m2_ = Mat3::Zero();
  Eigen::Matrix2d final_axes_ = Eigen::Matrix2d::Identity();  // columns: principal directions
  Eigen::Vector2d final_variances_m2_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d error_plane_m2_ = Eigen::Matrix2d::Zero();
  mutable std::vector<Level> levels_;
  mutable bool levels_complete_ = false;
};

}  // namespace cambench

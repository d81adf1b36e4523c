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

  int level_count() const { return static_cast<int>(levels_.size()); }
  double level(int k) const { return levels_[static_cast<std::size_t>(k)].pc; }
  double direct_hit_pc() const { return direct_hit_pc_; }
  // The region where the final Pc exceeds level k, taken as an ellipse of the encounter plane
  // (semi-axes along the final covariance's principal axes, found on the reward's own Pc method).
  const Eigen::Vector2d& danger_semi_axes_m(int k = 0) const {
    return levels_[static_cast<std::size_t>(k)].semi_axes_m;
  }

 private:
  struct Level {
    double pc = 0.0;
    Eigen::Vector2d semi_axes_m = Eigen::Vector2d::Zero();
    Eigen::Matrix2d to_unit_disk;   // plane -> the danger ellipse as the unit disk
    Eigen::Matrix2d error_in_disk;  // the error covariance in those coordinates
    Eigen::Matrix2d to_error_axes;  // those coordinates -> the error's principal axes
    Eigen::Vector2d error_sigma = Eigen::Vector2d::Zero();
  };
  bool active_ = false;
  double threshold_ = 0.0;
  double direct_hit_pc_ = 0.0;
  Eigen::Matrix<double, 2, 3> plane_axes_;   // inertial -> encounter plane (x, y)
  Vec3 relative_position_m_ = Vec3::Zero();  // debris minus protected, at TCA as predicted
  std::vector<Level> levels_;
};

}  // namespace cambench

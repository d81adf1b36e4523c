// Collision probability (design §7): the encounter plane from two states and covariances, and the Pc
// methods `circle`, `square-equal-area`, `square-circumscribing`, `chan`, `monte-carlo`, `chen-bai`.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cambench/base/types.h"
#include "cambench/conjunction/covariance.h"

namespace cambench {

// The 2-D problem: where the secondary passes relative to the primary, in the plane normal to the
// relative velocity at TCA, with the combined position covariance in the same axes.
struct EncounterPlane {
  double miss_x_m = 0.0;
  double miss_y_m = 0.0;
  double cov_xx_m2 = 0.0;
  double cov_xy_m2 = 0.0;
  double cov_yy_m2 = 0.0;
  double hbr_m = 0.0;  // combined hard-body radius

  // Axes along the covariance's principal axes: sigmas sx, sy and no correlation.
  static EncounterPlane from_sigmas(double miss_x_m, double miss_y_m, double sigma_x_m, double sigma_y_m,
                                    double hbr_m);
  double miss_m() const;
};

enum class PcStatus {
  kOk,
  kCovarianceRepaired,  // an eigenvalue was clipped; the message says which and to what
  kInvalid,             // pc is NaN; the message says why
};

// CARA's remediation of a conjunction-plane covariance that is not positive definite (Pc2D_Foster's
// RemediateCovariance2x2): eigenvalues below (kPlaneClipFactor * HBR)^2 are raised to it. A
// determinant within its round-off counts as not positive: the minor eigenvalue is then noise.
inline constexpr double kPlaneClipFactor = 1e-4;
std::string_view to_string(PcStatus status);  // "ok", "covariance-repaired", "invalid"

struct Encounter {
  EncounterPlane plane;
  Mat3 axes =
      Mat3::Identity();  // rows: the plane's x and y axes and the relative-velocity direction, inertial
  double relative_speed_mps = 0.0;
  // kCovarianceRepaired when the combined position covariance was not positive semi-definite beyond
  // round-off and its negative eigenvalues were clipped to 0 before the projection; kInvalid when they
  // were too large to clip (covariance.h). The message says which.
  PcStatus covariance_status = PcStatus::kOk;
  std::string covariance_message;
};

// The check of a combined position covariance before its projection (CARA's practice,
// docs/collision_probability.md): kOk when it is positive semi-definite to round-off;
// kCovarianceRepaired, its negative eigenvalues clipped to 0, when they lie within
// kMaxClippedEigenvalueRatio of the largest; kInvalid beyond. `covariance` is the matrix to project,
// `eigenvalues` those of the matrix as given (zero when its Cholesky test passed), `message` says what
// was found and done.
struct CombinedCovarianceCheck {
  PcStatus status = PcStatus::kOk;
  std::string message;
  Mat3 covariance = Mat3::Zero();
  EigenvalueRange eigenvalues;
};
CombinedCovarianceCheck check_combined_covariance(const Mat3& combined);

// x is along the miss vector's component normal to the relative velocity (any normal direction for a
// zero miss), z along v_secondary - v_primary, y = z x x; the miss is |r_secondary - r_primary| along
// x (CARA's convention: the states are at TCA). Covariances: 3x3 inertial position blocks; their sum
// is remediated or refused when it is not positive semi-definite (Encounter::covariance_status).
// Throws std::invalid_argument for a zero relative velocity or non-finite input.
Encounter encounter_from_states(const CartesianState& primary, const Mat3& cov_primary_m2,
                                const CartesianState& secondary, const Mat3& cov_secondary_m2, double hbr_m);

// Chan's series is used only where it holds: R at most this many sigma_min (or an isotropic
// covariance); outside, pc_chan reports invalid.
inline constexpr double kChanMaxHbrOverSigma = 0.3;

struct PcResult {
  double pc = std::numeric_limits<double>::quiet_NaN();
  PcStatus status = PcStatus::kInvalid;
  std::string message;
  // monte-carlo only: the confidence interval of the estimate and the sample count.
  double interval_low = std::numeric_limits<double>::quiet_NaN();
  double interval_high = std::numeric_limits<double>::quiet_NaN();
  std::int64_t samples = 0;
};

// Integral of the 2-D Gaussian over the HBR disk: adaptive Gauss-Kronrod over the disk's chords
// (u = R sin theta), the inner chord probability from erfc without cancellation. Relative accuracy
// ~1e-12 for covariance aspect ratios up to 1e6 and Pc down to 1e-300.
PcResult pc_circle(const EncounterPlane& plane);
// Squares aligned with the covariance's principal axes: side 2 R (circumscribing) or sqrt(pi) R
// (equal area). Products of normal interval probabilities.
PcResult pc_square_circumscribing(const EncounterPlane& plane);
PcResult pc_square_equal_area(const EncounterPlane& plane);
// Chan's series: the Gaussian made isotropic by scaling, the ellipse the disk becomes replaced by the
// circle of equal area; exact for an isotropic covariance.
PcResult pc_chan(const EncounterPlane& plane);

// The most samples one estimate draws: about 1,000 s at the measured 1e7 samples/s.
inline constexpr std::int64_t kMaxMonteCarloSamples = 10'000'000'000;
struct MonteCarloOptions {
  std::int64_t samples = 10'000'000;  // 1..kMaxMonteCarloSamples
  std::uint64_t seed = 1;
  double confidence = 0.99;  // of the Wilson score interval, in (0, 1)
  bool IsValid(std::string* error) const;
};
// Samples the relative position in the encounter plane; Pc = hits / samples with a Wilson interval.
PcResult pc_monte_carlo(const EncounterPlane& plane, const MonteCarloOptions& options = {});

// Space Navigator's closed form (Chen & Bai) from the two states at closest approach, per-object
// position sigmas (N, T, W) and radii (design §7, including its 1e-6 guard on zero denominators).
PcResult pc_chen_bai(const CartesianState& primary, const Vec3& sigma_primary_ntw_m, double radius_primary_m,
                     const CartesianState& secondary, const Vec3& sigma_secondary_ntw_m,
                     double radius_secondary_m);

// ---- One list of methods, one dispatch (the CLI's `pc --method` and the environment's `pc_method`).

enum class PcMethod { kCircle, kSquareEqualArea, kSquareCircumscribing, kChan, kMonteCarlo, kChenBai };
inline constexpr std::array<PcMethod, 6> kPcMethods{
    PcMethod::kCircle, PcMethod::kSquareEqualArea, PcMethod::kSquareCircumscribing,
    PcMethod::kChan,   PcMethod::kMonteCarlo,      PcMethod::kChenBai};
// "circle", "square-equal-area", "square-circumscribing", "chan", "monte-carlo", "chen-bai".
std::string_view to_string(PcMethod method);
// Throws std::invalid_argument naming `name` and listing the valid names.
PcMethod pc_method_by_name(std::string_view name);
// Every method but monte-carlo: its estimate draws 10^7 samples, which would dominate an episode's
// cost, and it rounds a Pc below 1e-7 to 0; an episode's Pc must be exact.
bool usable_in_episodes(PcMethod method);
// The names, in kPcMethods order, of all methods or of those usable in episodes.
std::vector<std::string> pc_method_names(bool episodes_only = false);

// What chen-bai takes instead of an encounter plane: both states at closest approach, per-object
// position sigmas (N, T, W) and radii.
struct ChenBaiInput {
  CartesianState primary;
  Vec3 sigma_primary_ntw_m = Vec3::Zero();
  double radius_primary_m = 0.0;
  CartesianState secondary;
  Vec3 sigma_secondary_ntw_m = Vec3::Zero();
  double radius_secondary_m = 0.0;
};

// One method on one conjunction: the encounter plane for every method but chen-bai, `chen_bai` for
// that one (without it the result is invalid and says so).
PcResult evaluate_pc(PcMethod method, const EncounterPlane& plane, const ChenBaiInput* chen_bai = nullptr,
                     const MonteCarloOptions& monte_carlo = {});
// The same on an encounter: a repair of its combined covariance makes an ok result
// covariance-repaired, a refusal makes it invalid; the message says which.
PcResult evaluate_pc(PcMethod method, const Encounter& encounter, const ChenBaiInput* chen_bai = nullptr,
                     const MonteCarloOptions& monte_carlo = {});

// 1 - prod(1 - p_i), summed in log space so that many small probabilities keep their precision.
double combine_probabilities(std::span<const double> probabilities);

// P(a <= Z <= b) for a standard normal Z, accurate to a few ulp in the tails and for short intervals.
double normal_interval_probability(double a, double b);

}  // namespace cambench

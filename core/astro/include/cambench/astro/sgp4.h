// SGP4/SDP4, the analytic propagator of NORAD's element sets, written from the published algorithm
// (Hoots & Roehrich, Spacetrack Report #3, 1980; Vallado, Crawford, Hujsak & Kelso, "Revisiting
// Spacetrack Report #3", AIAA 2006-6753): WGS72 constants, near-earth SGP4 and deep-space SDP4 with
// lunar-solar periodics and the 12 h and 24 h resonances, in either operation mode.
//
// States are in TEME, the "true equator, mean equinox" frame of the element set's epoch that SGP4
// works in, in metres and m/s.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "cambench/base/error.h"
#include "cambench/astro/tle.h"
#include "cambench/base/types.h"

namespace cambench {

// 'i' is the "improved" mode of Vallado et al. (their verification file's); 'a' reproduces AFSPC's
// operational code (its sidereal time and node handling for the Lyddane choice).
enum class Sgp4Mode { kImproved, kAfspc };

// The algorithm's own error codes, under their published numbers.
enum class Sgp4ErrorCode {
  kMeanEccentricity = 1,       // mean eccentricity out of [-0.001, 1)
  kMeanMotion = 2,             // mean motion not positive
  kPerturbedEccentricity = 3,  // eccentricity after lunar-solar periodics out of [0, 1]
  kSemiLatusRectum = 4,        // semi-latus rectum negative
  kDecayed = 6,                // the orbit's radius is below one Earth radius
  // cambench's own: a time that is not finite or more than kMaxSgp4Minutes from the epoch (the
  // resonance integration's cost grows with the time; no element set means anything that far).
  kTimeOutOfRange = 7,
};
inline constexpr double kMaxSgp4Minutes = 1e8;  // 190 years

// "SGP4: object 28872 at 55 min from its epoch (2005-11-29T00:28:58.939104): the satellite has decayed
// (radius below the Earth's, code 6)".
class Sgp4Error : public Error {
 public:
  Sgp4Error(Sgp4ErrorCode code, std::int64_t catalog_number, double minutes_since_epoch,
            const std::string& what)
      : Error(what),
        code_(code),
        catalog_number_(catalog_number),
        minutes_since_epoch_(minutes_since_epoch) {}
  Sgp4ErrorCode code() const { return code_; }
  std::int64_t catalog_number() const { return catalog_number_; }
  double minutes_since_epoch() const { return minutes_since_epoch_; }

 private:
  Sgp4ErrorCode code_;
  std::int64_t catalog_number_;
  double minutes_since_epoch_;
};

// The outcome of one evaluation when errors are values rather than exceptions (screening loops).
struct Sgp4State {
  CartesianState teme;  // m, m/s; meaningful only when ok()
  int error_code = 0;   // 0 or an Sgp4ErrorCode
  bool ok() const { return error_code == 0; }
};

// One object's SGP4 model: the initialisation is done once, evaluations are const and thread-safe.
// Copies share the (immutable) model.
class Sgp4 {
 public:
  explicit Sgp4(const TwoLineElementSet& tle, Sgp4Mode mode = Sgp4Mode::kImproved);

  // The TEME state `minutes` after the element set's epoch (negative: before it). Throws Sgp4Error.
  CartesianState state_at_minutes(double minutes) const;
  // The same `mjd2000_days` (UTC days since 2000-01-01T00:00) from the epoch.
  CartesianState state_at_mjd2000(double mjd2000_days) const;
  // The same without throwing.
  Sgp4State evaluate_minutes(double minutes) const noexcept;

  const TwoLineElementSet& elements() const;
  double epoch_mjd2000() const { return elements().epoch_mjd2000; }
  // SDP4 (period of 225 min or more) rather than SGP4.
  bool deep_space() const;
  // The error an evaluation's code stands for, as thrown by state_at_minutes.
  Sgp4Error error(int code, double minutes) const;

 private:
  struct Model;
  std::shared_ptr<const Model> model_;
};

// What a code means, in words ("the satellite has decayed (radius below the Earth's)").
std::string sgp4_error_meaning(int code);

}  // namespace cambench

// Reader of CCSDS Conjunction Data Messages in KVN form, versions 1.0 and 2.0 (CCSDS 508.0).
//
// Keeps what collision probability and scenario import need: TCA, both objects' states and their
// RTN position/velocity covariance (the 6x6 block of a 6x6 or larger lower triangle), and the
// hard-body radius from the v2 `HBR` key or a `COMMENT HBR = x [m]` line. Every keyword is checked
// against the standard's list, every number and date strictly; an error names file, line and key.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cambench/base/error.h"
#include "cambench/base/types.h"
#include "cambench/conjunction/collision_probability.h"

namespace cambench {

// "FILE:LINE: KEY: what is wrong".
class CdmError : public Error {
 public:
  using Error::Error;
};

struct CdmObject {
  Mat6 covariance_rtn = Mat6::Zero();  // [R, T, N, R_DOT, T_DOT, N_DOT], SI units
  CartesianState state;                // inertial, m and m/s (see Cdm::frame_note for ITRF)
  std::optional<double> hbr_m;         // the v2 HBR key of this object
  std::string label;                   // OBJECT1 or OBJECT2
  std::string designator;              // OBJECT_DESIGNATOR
  std::string name;                    // OBJECT_NAME
  std::string ref_frame;               // as written (EME2000, GCRF, ITRF, ...)
};

struct Cdm {
  std::string source;   // file name or label given to the parser
  std::string version;  // CCSDS_CDM_VERS
  std::string message_id;
  std::string tca_utc;  // as written
  double tca_mjd2000 = 0.0;
  std::optional<double> miss_distance_m;
  std::optional<double> collision_probability;  // the originator's value, if given
  std::optional<double> comment_hbr_m;          // from a `COMMENT HBR = x [m]` line
  std::vector<CdmObject> objects;               // OBJECT1, OBJECT2
  std::string frame_note;                       // how the states were made inertial, for provenance

  // The combined hard-body radius: `override_m` if given, else the HBR key(s) (one radius for the
  // pair, or the sum of the two objects'), else the COMMENT value; nothing if none of these exists.
  std::optional<double> hbr_m(std::optional<double> override_m = std::nullopt) const;
};

// The encounter of the message's two objects: their RTN position covariances expressed in inertial
// axes, combined in the plane normal to the relative velocity, with this hard-body radius.
Encounter encounter_from_cdm(const Cdm& cdm, double hbr_m);

// What the reader accepts but a user should hear of: an object's 6x6 covariance that is not positive
// semi-definite beyond round-off (its position block passed the reader's checks: the defect is in the
// velocity part or in the block as a whole), a combined position covariance that Pc must remediate.
std::vector<std::string> cdm_covariance_notes(const Cdm& cdm);
// The sum of the objects' RTN position covariances, each in inertial axes.
Mat3 combined_position_covariance(const Cdm& cdm);

// Throws CdmError (also for a file that cannot be read).
Cdm read_cdm_file(const std::string& path);
Cdm parse_cdm(std::string_view text, const std::string& source);

}  // namespace cambench

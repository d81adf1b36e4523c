#include "cambench/scenarios/cdm.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "cambench/astro/frames.h"
#include "cambench/astro/time.h"
#include "cambench/base/files.h"
#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "cambench/conjunction/covariance.h"
#include "text_file.h"

namespace cambench {
namespace {

// Keywords of CCSDS 508.0 (CDM 1.0 and 2.0) before the first OBJECT line: header and relative
// metadata/data.
const std::set<std::string, std::less<>>& header_keywords() {
  static const std::set<std::string, std::less<>> keys = {"CCSDS_CDM_VERS",
                                                          "CREATION_DATE",
                                                          "ORIGINATOR",
                                                          "MESSAGE_FOR",
                                                          "MESSAGE_ID",
                                                          "CLASSIFICATION",
                                                          "CONJUNCTION_ID",
                                                          "TCA",
                                                          "MISS_DISTANCE",
                                                          "MAHALANOBIS_DISTANCE",
                                                          "RELATIVE_SPEED",
                                                          "RELATIVE_POSITION_R",
                                                          "RELATIVE_POSITION_T",
                                                          "RELATIVE_POSITION_N",
                                                          "RELATIVE_VELOCITY_R",
                                                          "RELATIVE_VELOCITY_T",
                                                          "RELATIVE_VELOCITY_N",
                                                          "APPROACH_ANGLE",
                                                          "START_SCREEN_PERIOD",
                                                          "STOP_SCREEN_PERIOD",
                                                          "SCREEN_TYPE",
                                                          "SCREEN_VOLUME_FRAME",
                                                          "SCREEN_VOLUME_SHAPE",
                                                          "SCREEN_VOLUME_RADIUS",
                                                          "SCREEN_VOLUME_X",
                                                          "SCREEN_VOLUME_Y",
                                                          "SCREEN_VOLUME_Z",
                                                          "SCREEN_ENTRY_TIME",
                                                          "SCREEN_EXIT_TIME",
                                                          "SCREEN_PC_THRESHOLD",
                                                          "COLLISION_PERCENTILE",
                                                          "COLLISION_PROBABILITY",
                                                          "COLLISION_PROBABILITY_METHOD",
                                                          "COLLISION_MAX_PROBABILITY",
                                                          "COLLISION_MAX_PC_METHOD",
                                                          "SEFI_COLLISION_PROBABILITY",
                                                          "SEFI_COLLISION_PROBABILITY_METHOD",
                                                          "SEFI_FRAGMENTATION_MODEL",
                                                          "PREVIOUS_MESSAGE_ID",
                                                          "PREVIOUS_MESSAGE_EPOCH",
                                                          "NEXT_MESSAGE_EPOCH"};
  return keys;
}

// The lower triangles of the RTN covariance (to 9x9: drag, SRP, thrust) and of v2's XYZ alternative.
const std::set<std::string, std::less<>>& covariance_keywords() {
  static const std::set<std::string, std::less<>> keys = [] {
    std::set<std::string, std::less<>> k;
    for (const auto& axes :
         {std::array<const char*, 9>{"R", "T", "N", "RDOT", "TDOT", "NDOT", "DRG", "SRP", "THR"},
          std::array<const char*, 9>{"X", "Y", "Z", "XDOT", "YDOT", "ZDOT", "DRG", "SRP", "THR"}}) {
      for (int i = 0; i < 9; ++i) {
        for (int j = 0; j <= i; ++j) k.insert(std::string("C") + axes[i] + "_" + axes[j]);
      }
    }
    return k;
  }();
  return keys;
}

// Keywords of an object's section: metadata, OD and additional parameters, state and covariances.
const std::set<std::string, std::less<>>& object_keywords() {
  static const std::set<std::string, std::less<>> keys = [] {
    std::set<std::string, std::less<>> k = {"OBJECT",
                                            "OBJECT_DESIGNATOR",
                                            "CATALOG_NAME",
                                            "OBJECT_NAME",
                                            "INTERNATIONAL_DESIGNATOR",
                                            "OBJECT_TYPE",
                                            "OPERATOR_CONTACT_POSITION",
                                            "OPERATOR_ORGANIZATION",
                                            "OPERATOR_PHONE",
                                            "OPERATOR_EMAIL",
                                            "ODM_MSG_LINK",
                                            "ADM_MSG_LINK",
                                            "OBS_BEFORE_NEXT_MESSAGE",
                                            "EPHEMERIS_NAME",
                                            "COVARIANCE_METHOD",
                                            "COVARIANCE_SOURCE",
                                            "MANEUVERABLE",
                                            "ORBIT_CENTER",
                                            "REF_FRAME",
                                            "ALT_COV_TYPE",
                                            "ALT_COV_REF_FRAME",
                                            "GRAVITY_MODEL",
                                            "ATMOSPHERIC_MODEL",
                                            "N_BODY_PERTURBATIONS",
                                            "SOLAR_RAD_PRESSURE",
                                            "EARTH_TIDES",
                                            "INTRACK_THRUST",
                                            "TIME_LASTOB_START",
                                            "TIME_LASTOB_END",
                                            "RECOMMENDED_OD_SPAN",
                                            "ACTUAL_OD_SPAN",
                                            "OBS_AVAILABLE",
                                            "OBS_USED",
                                            "TRACKS_AVAILABLE",
                                            "TRACKS_USED",
                                            "RESIDUALS_ACCEPTED",
                                            "WEIGHTED_RMS",
                                            "OD_EPOCH",
                                            "AREA_PC",
                                            "AREA_PC_MIN",
                                            "AREA_PC_MAX",
                                            "AREA_DRG",
                                            "AREA_SRP",
                                            "OEB_PARENT_FRAME",
                                            "OEB_PARENT_FRAME_EPOCH",
                                            "OEB_Q1",
                                            "OEB_Q2",
                                            "OEB_Q3",
                                            "OEB_QC",
                                            "OEB_MAX",
                                            "OEB_INT",
                                            "OEB_MIN",
                                            "AREA_ALONG_OEB_MAX",
                                            "AREA_ALONG_OEB_INT",
                                            "AREA_ALONG_OEB_MIN",
                                            "RCS",
                                            "RCS_MIN",
                                            "RCS_MAX",
                                            "VM_ABSOLUTE",
                                            "VM_APPARENT_MIN",
                                            "VM_APPARENT",
                                            "VM_APPARENT_MAX",
                                            "REFLECTANCE",
                                            "MASS",
                                            "HBR",
                                            "CD_AREA_OVER_MASS",
                                            "CR_AREA_OVER_MASS",
                                            "THRUST_ACCELERATION",
                                            "SEDR",
                                            "MIN_DV",
                                            "MAX_DV",
                                            "LEAD_TIME_REQD_BEFORE_TCA",
                                            "APOAPSIS_ALTITUDE",
                                            "PERIAPSIS_ALTITUDE",
                                            "INCLINATION",
                                            "COV_CONFIDENCE",
                                            "COV_CONFIDENCE_METHOD",
                                            "SCREENING_DATA_SOURCE",
                                            "DCP_DENSITY_FORECAST_UNCERTAINTY",
                                            "DENSITY_FORECAST_UNCERTAINTY",
                                            "DCP_SENSITIVITY_VECTOR_POSITION",
                                            "DCP_SENSITIVITY_VECTOR_VELOCITY",
                                            "CSCALE_FACTOR",
                                            "CSCALE_FACTOR_MIN",
                                            "CSCALE_FACTOR_MAX",
                                            "X",
                                            "Y",
                                            "Z",
                                            "X_DOT",
                                            "Y_DOT",
                                            "Z_DOT",
                                            "CSIG3EIGVEC3"};
    k.insert(covariance_keywords().begin(), covariance_keywords().end());
    return k;
  }();
  return keys;
}

constexpr std::array<const char*, 6> kRtnAxes = {"R", "T", "N", "RDOT", "TDOT", "NDOT"};
// The keyword of the RTN covariance entry (row, col), row >= col: CT_R for (1, 0).
std::string covariance_key(int row, int col) {
  return std::string("C") + kRtnAxes[static_cast<std::size_t>(row)] + "_" +
         kRtnAxes[static_cast<std::size_t>(col)];
}
constexpr std::array<const char*, 6> kStateKeys = {"X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT"};

// "OBJECT2 CR_R": the key as an error message names it.
std::string qualified(const std::string& label, std::string_view key) {
  std::string out = label;
  out += ' ';
  out += key;
  return out;
}

// Splits "value [unit]" into value and unit; false for a ']' without its '['.
bool split_unit(std::string_view* value, std::string* unit) {
  if (value->empty() || value->back() != ']') return true;
  const auto open = value->rfind('[');
  if (open == std::string_view::npos) return false;
  *unit = std::string(detail::trim_line(value->substr(open + 1, value->size() - open - 2)));
  *value = detail::trim_line(value->substr(0, open));
  return true;
}

struct Entry {
  std::string value;
  std::string unit;  // inside [...] at the end, if any
  int line = 0;
};

// One section: the header, or an object's.
struct Section {
  std::map<std::string, Entry, std::less<>> entries;
  int first_line = 0;
};

class Parser {
 public:
  Parser(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

  Cdm parse() {
    split_sections();
    Cdm cdm;
    cdm.source = source_;
    const Section& h = header_;
    cdm.version = required(h, "CCSDS_CDM_VERS", "").value;
    if (cdm.version != "1.0" && cdm.version != "2.0") {
      fail(h.entries.at("CCSDS_CDM_VERS").line, "CCSDS_CDM_VERS",
           "version " + quoted_value(cdm.version) + " is not 1.0 or 2.0");
    }
    if (const Entry* e = find(h, "MESSAGE_ID")) cdm.message_id = e->value;
    const Entry& tca = required(h, "TCA", "");
    cdm.tca_utc = tca.value;
    cdm.tca_mjd2000 = date(tca, "TCA");
    for (const char* key : {"CREATION_DATE", "START_SCREEN_PERIOD", "STOP_SCREEN_PERIOD", "SCREEN_ENTRY_TIME",
                            "SCREEN_EXIT_TIME", "PREVIOUS_MESSAGE_EPOCH", "NEXT_MESSAGE_EPOCH"}) {
      if (const Entry* e = find(h, key)) date(*e, key);
    }
    if (const Entry* e = find(h, "MISS_DISTANCE")) cdm.miss_distance_m = number(*e, "MISS_DISTANCE", {"m"});
    if (const Entry* e = find(h, "COLLISION_PROBABILITY")) {
      cdm.collision_probability = number(*e, "COLLISION_PROBABILITY", {});
    }
    cdm.comment_hbr_m = comment_hbr_;
    if (objects_.size() != 2) {
      fail(last_line_, "OBJECT",
           "expected sections OBJECT1 and OBJECT2, found " + std::to_string(objects_.size()));
    }
    for (std::size_t k = 0; k < objects_.size(); ++k) {
      cdm.objects.push_back(object(objects_[k], "OBJECT" + std::to_string(k + 1)));
    }
    const auto is_itrf = [](const CdmObject& o) { return o.ref_frame.rfind("ITRF", 0) == 0; };
    const bool itrf = is_itrf(cdm.objects[0]);
    if (itrf != is_itrf(cdm.objects[1])) {
      // The ITRF-aligned inertial frame is not EME2000: mixing them would misplace one object.
      fail(objects_[1].entries.at("REF_FRAME").line, "OBJECT2 REF_FRAME",
           quoted_value(cdm.objects[1].ref_frame) + " while OBJECT1 is in " +
               quoted_value(cdm.objects[0].ref_frame) +
               ": objects in an Earth-fixed and an inertial frame are not supported");
    }
    cdm.frame_note = itrf ? "ITRF states taken into the inertial frame aligned with ITRF at TCA "
                            "(v_inertial = v_ITRF + omega x r, omega = 7.292115e-5 rad/s)"
                          : "inertial states (EME2000/GCRF/ICRF treated as inertial)";
    return cdm;
  }

 private:
  [[noreturn]] void fail(int line, std::string_view key, const std::string& why) const {
    std::ostringstream msg;
    msg << source_ << ":" << line << ": " << key << ": " << why;
    throw CdmError(msg.str());
  }

  void split_sections() {
    Section* current = &header_;
    header_.first_line = 1;
    int line_number = 0;
    for (const std::string_view raw : split(text_, '\n')) {
      ++line_number;
      const std::string_view line = detail::trim_line(raw);
      if (line.empty()) continue;
      last_line_ = line_number;
      if (line.rfind("COMMENT", 0) == 0) {
        read_comment(line, line_number);
        continue;
      }
      const auto eq = line.find('=');
      if (eq == std::string_view::npos) fail(line_number, line, "not a KEY = VALUE line");
      const std::string key(detail::trim_line(line.substr(0, eq)));
      std::string_view value = detail::trim_line(line.substr(eq + 1));
      std::string unit;
      if (!split_unit(&value, &unit)) fail(line_number, key, "unit without '['");
      if (key == "OBJECT") {
        objects_.emplace_back();
        current = &objects_.back();
        current->first_line = line_number;
      }
      const bool user_defined = key.rfind("USER_DEFINED_", 0) == 0;
      const auto& allowed = current == &header_ ? header_keywords() : object_keywords();
      if (!user_defined && !allowed.count(key)) {
        const bool elsewhere = (current == &header_ ? object_keywords() : header_keywords()).count(key) > 0;
        fail(line_number, key,
             elsewhere ? std::string("keyword not allowed ") +
                             (current == &header_ ? "before OBJECT = OBJECT1" : "inside an object's section")
                       : "unknown keyword");
      }
      if (value.empty()) fail(line_number, key, "no value");
      auto [it, inserted] = current->entries.emplace(key, Entry{std::string(value), unit, line_number});
      // The drag/SRP/thrust entries have the same names in the RTN and the alternative XYZ covariance.
      static const std::set<std::string, std::less<>> kShared = {"CDRG_DRG", "CSRP_DRG", "CSRP_SRP",
                                                                 "CTHR_DRG", "CTHR_SRP", "CTHR_THR"};
      if (!inserted && kShared.count(key)) {
        number(Entry{std::string(value), unit, line_number}, key, {}, /*check_unit=*/false);
      } else if (!inserted) {
        fail(line_number, key,
             "given twice in this section (first on line " + std::to_string(it->second.line) + ")");
      }
    }
  }

  // `COMMENT HBR = 10 [m]` (or without a unit): the hard-body radius CARA puts in a comment.
  void read_comment(std::string_view line, int line_number) {
    std::string_view rest = detail::trim_line(line.substr(7));
    if (rest.rfind("HBR", 0) != 0) return;
    rest = detail::trim_line(rest.substr(3));
    if (rest.empty() || rest.front() != '=') return;
    rest = detail::trim_line(rest.substr(1));
    std::string unit;
    if (!split_unit(&rest, &unit)) fail(line_number, "COMMENT HBR", "unit without '['");
    const Entry e{std::string(rest), unit, line_number};
    // Two radii in one CDM: which one is meant cannot be told, so neither silently wins.
    if (comment_hbr_) fail(line_number, "COMMENT HBR", "given a second time");
    comment_hbr_ = number(e, "COMMENT HBR", {"m"});
    if (!(*comment_hbr_ > 0.0)) fail(line_number, "COMMENT HBR", "must be positive");
  }

  const Entry* find(const Section& s, std::string_view key) const {
    const auto it = s.entries.find(key);
    return it == s.entries.end() ? nullptr : &it->second;
  }

  const Entry& required(const Section& s, std::string_view key, const std::string& owner) const {
    const Entry* e = find(s, key);
    if (!e) {
      const int line =
          &s == &header_ ? (objects_.empty() ? last_line_ : objects_.front().first_line) : s.first_line;
      fail(line, owner.empty() ? std::string(key) : owner + " " + std::string(key),
           "missing" + std::string(&s == &header_ ? " from the header" : " from this object's section"));
    }
    return *e;
  }

  // A finite number; when the line gives a unit it must be one of `units` (empty: dimensionless).
  double number(const Entry& e, std::string_view key, std::initializer_list<const char*> units,
                bool check_unit = true) const {
    double value = 0.0;
    try {
      value = parse_finite_double(e.value, "value");
    } catch (const std::invalid_argument&) {
      fail(e.line, key, quoted_value(e.value) + " is not a finite number");
    }
    if (check_unit && !e.unit.empty()) {
      bool ok = false;
      std::string expected;
      for (const char* u : units) {
        ok |= e.unit == u;
        expected += (expected.empty() ? "" : " or ") + std::string("[") + u + "]";
      }
      if (!ok) fail(e.line, key, "unit [" + e.unit + "], expected " + (expected.empty() ? "none" : expected));
    }
    return value;
  }

  double date(const Entry& e, std::string_view key) const {
    try {
      return parse_utc_to_mjd2000(e.value);
    } catch (const std::invalid_argument& err) {
      fail(e.line, key, err.what());
    }
  }

  CdmObject object(const Section& s, const std::string& label) const {
    CdmObject o;
    o.label = required(s, "OBJECT", label).value;
    if (o.label != label)
      fail(s.first_line, "OBJECT", "expected " + label + ", got " + quoted_value(o.label));
    if (const Entry* e = find(s, "OBJECT_DESIGNATOR")) o.designator = e->value;
    if (const Entry* e = find(s, "OBJECT_NAME")) o.name = e->value;
    if (const Entry* e = find(s, "ORBIT_CENTER"); e && e->value != "EARTH") {
      fail(e->line, "ORBIT_CENTER", "only EARTH is supported, got " + quoted_value(e->value));
    }
    const Entry& frame = required(s, "REF_FRAME", label);
    o.ref_frame = frame.value;
    const bool inertial = o.ref_frame == "EME2000" || o.ref_frame == "GCRF" || o.ref_frame == "ICRF";
    const bool itrf = o.ref_frame.rfind("ITRF", 0) == 0;
    if (!inertial && !itrf) {
      fail(frame.line, label + " REF_FRAME",
           "frame " + quoted_value(o.ref_frame) +
               " is not supported (EME2000, GCRF, ICRF are used as inertial; ITRF* is converted)");
    }
    Vec6 x;
    for (int k = 0; k < 6; ++k) {
      const Entry& e = required(s, kStateKeys[static_cast<std::size_t>(k)], label);
      x[k] =
          1e3 * number(e, qualified(label, kStateKeys[static_cast<std::size_t>(k)]), {k < 3 ? "km" : "km/s"});
    }
    o.state = CartesianState::from_vector(x);
    if (itrf) {
      // The inertial frame that coincides with ITRF at TCA: positions are unchanged, velocities gain
      // the Earth's rotation. A rotation common to both objects changes no relative quantity.
      const Vec3 omega(0.0, 0.0, 7.292115e-5);
      o.state.velocity_mps += omega.cross(o.state.position_m);
    }
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j <= i; ++j) {
        const std::string key = covariance_key(i, j);
        const int velocities = (i >= 3) + (j >= 3);
        const char* unit = velocities == 0 ? "m**2" : velocities == 1 ? "m**2/s" : "m**2/s**2";
        const double v = number(required(s, key, label), qualified(label, key), {unit});
        o.covariance_rtn(i, j) = o.covariance_rtn(j, i) = v;
      }
    }
    // What no covariance can hold is refused here, at its line, in the position block that collision
    // probability reads (the velocity part of a published example has a correlation of -1.4: it is
    // reported by cdm_covariance_notes). What clipping can remediate is left to the Pc methods.
    if (const auto p = covariance_entry_problem(Mat3(o.covariance_rtn.topLeftCorner<3, 3>()))) {
      const std::string key = covariance_key(p->row, p->col);
      fail(required(s, key, label).line, qualified(label, key), p->what);
    }
    // Every covariance entry must be a number, also those beyond the 6x6 block used here (whose
    // units mix kg and m and are not checked).
    for (const auto& [key, e] : s.entries) {
      if (covariance_keywords().count(key)) number(e, qualified(label, key), {}, /*check_unit=*/false);
    }
    if (const Entry* e = find(s, "HBR")) {
      o.hbr_m = number(*e, label + " HBR", {"m"});
      if (!(*o.hbr_m > 0.0)) fail(e->line, label + " HBR", "must be positive");
    }
    return o;
  }

  std::string_view text_;
  std::string source_;
  Section header_;
  std::vector<Section> objects_;
  std::optional<double> comment_hbr_;
  int last_line_ = 0;
};

}  // namespace

std::optional<double> Cdm::hbr_m(std::optional<double> override_m) const {
  if (override_m) return override_m;
  std::optional<double> sum;
  for (const CdmObject& o : objects) {
    if (o.hbr_m) sum = sum.value_or(0.0) + *o.hbr_m;
  }
  if (sum) return sum;
  return comment_hbr_m;
}

std::vector<std::string> cdm_covariance_notes(const Cdm& cdm) {
  std::vector<std::string> notes;
  for (const CdmObject& o : cdm.objects) {
    std::string why;
    if (const auto p = covariance_entry_problem(o.covariance_rtn)) {
      why = covariance_key(p->row, p->col) + " " + p->what;
    } else if (const EigenvalueRange r = eigenvalue_range(o.covariance_rtn); r.negative_beyond_round_off()) {
      why = "eigenvalues " + format_double(r.smallest) + " to " + format_double(r.largest);
    }
    if (!why.empty())
      notes.push_back(o.label + ": the 6x6 RTN covariance is not positive semi-definite (" + why + ")");
  }
  if (const CombinedCovarianceCheck c = check_combined_covariance(combined_position_covariance(cdm));
      c.status != PcStatus::kOk) {
    notes.push_back("the combined position covariance is not positive semi-definite (eigenvalues " +
                    format_double(c.eigenvalues.smallest) + " to " + format_double(c.eigenvalues.largest) +
                    " m^2): " +
                    (c.status == PcStatus::kCovarianceRepaired ? "Pc clips its negative eigenvalues to 0"
                                                               : "too far from one to clip"));
  }
  return notes;
}

Mat3 combined_position_covariance(const Cdm& cdm) {
  Mat3 sum = Mat3::Zero();
  for (const CdmObject& o : cdm.objects)
    sum += covariance_rtn_to_inertial(o.covariance_rtn.topLeftCorner<3, 3>(), o.state);
  return sum;
}

Encounter encounter_from_cdm(const Cdm& cdm, double hbr_m) {
  const CdmObject& a = cdm.objects.at(0);
  const CdmObject& b = cdm.objects.at(1);
  return encounter_from_states(
      a.state, covariance_rtn_to_inertial(a.covariance_rtn.topLeftCorner<3, 3>(), a.state), b.state,
      covariance_rtn_to_inertial(b.covariance_rtn.topLeftCorner<3, 3>(), b.state), hbr_m);
}

Cdm parse_cdm(std::string_view text, const std::string& source) {
  if (starts_with_byte_order_mark(text)) throw CdmError(source + ":1: " + std::string(kByteOrderMarkMessage));
  // A file cut inside its last number reads as another number (4.50e-05 cut to 4.50). Published CDMs
  // may end without a line break, but then with the number's unit or with a value that is not a
  // number (a date): a last line holding a bare number and no line break is refused.
  const std::size_t last_break = text.find_last_of('\n');
  const std::string_view last =
      detail::trim_line(last_break == std::string_view::npos ? text : text.substr(last_break + 1));
  const std::size_t equals = last.find('=');
  if (equals != std::string_view::npos && last.rfind("COMMENT", 0) != 0) {
    const std::string_view value = detail::trim_line(last.substr(equals + 1));
    const bool bare_number =
        !value.empty() && value.find_first_not_of("0123456789.eE+-") == std::string_view::npos;
    if (bare_number) {
      const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
      const std::string key(detail::trim_line(last.substr(0, equals)));
      throw CdmError(source + ":" + std::to_string(line) + ": " + key +
                     ": the file ends inside this number (no unit, no line break after it): cut short?");
    }
  }
  return Parser(text, source).parse();
}

Cdm read_cdm_file(const std::string& path) {
  // A CDM or a scenario file is kilobytes: anything past 16 MiB is not one (or a device).
  std::optional<std::string> text;
  try {
    text = read_text_file(path, std::uintmax_t{16} << 20);
  } catch (const std::runtime_error& e) {
    throw CdmError(e.what());
  }
  if (!text) throw CdmError(path + ": cannot open the file");
  return parse_cdm(*text, path);
}

}  // namespace cambench

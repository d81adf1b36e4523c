// EnvironmentOptions: the presets, every `--env` key with its parser and printer, and the checks.
#include <cmath>
#include <functional>
#include <stdexcept>

#include "cambench/astro/frames.h"
#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "cambench/env/environment.h"

namespace cambench {

namespace {

bool parse_bool(std::string_view text, std::string_view key) {
  if (text == "1" || text == "true" || text == "on") return true;
  if (text == "0" || text == "false" || text == "off") return false;
  throw std::invalid_argument(std::string(key) + ": expected on/off, true/false or 1/0, got " +
                              quoted_value(text));
}

// One number for all three axes or three comma-separated numbers.
Vec3 parse_vec3(std::string_view text, std::string_view key) {
  const auto parts = split(text, ',');
  if (parts.size() == 1) {
    const double v = parse_finite_double(parts[0], key);
    return Vec3(v, v, v);
  }
  if (parts.size() != 3)
    throw std::invalid_argument(std::string(key) + ": expected one number or three (R,T,N), got " +
                                quoted_value(text));
  return Vec3(parse_finite_double(parts[0], key), parse_finite_double(parts[1], key),
              parse_finite_double(parts[2], key));
}

std::string vec3_text(const Vec3& v) {
  return format_double(v.x()) + "," + format_double(v.y()) + "," + format_double(v.z());
}

struct OptionKey {
  const char* name;
  std::function<void(EnvironmentOptions&, std::string_view)> set;
  std::function<std::string(const EnvironmentOptions&)> get;
};

OptionKey number_key(const char* name, double EnvironmentOptions::*field) {
  return {name, [=](EnvironmentOptions& o, std::string_view v) { o.*field = parse_finite_double(v, name); },
          [=](const EnvironmentOptions& o) { return format_double(o.*field); }};
}

OptionKey vec3_key(const char* name, Vec3 EnvironmentOptions::*field) {
  return {name, [=](EnvironmentOptions& o, std::string_view v) { o.*field = parse_vec3(v, name); },
          [=](const EnvironmentOptions& o) { return vec3_text(o.*field); }};
}

OptionKey threshold_key(const char* name, RewardComponent c) {
  const auto i = static_cast<std::size_t>(c);
  return {name,
          [=](EnvironmentOptions& o, std::string_view v) {
            o.thresholds.values[i] = parse_finite_double(v, name);
          },
          [=](const EnvironmentOptions& o) { return format_double(o.thresholds.values[i]); }};
}

// A key that takes one of two names, each standing for a value of the field.
template <typename T>
OptionKey choice_key(const char* name, T EnvironmentOptions::*field, const char* first, T first_value,
                     const char* second, T second_value) {
  return {name,
          [=](EnvironmentOptions& o, std::string_view v) {
            if (v == first)
              o.*field = first_value;
            else if (v == second)
              o.*field = second_value;
            else
              throw std::invalid_argument(std::string(name) + ": expected " + first + " or " + second +
                                          ", got " + quoted_value(v));
          },
          [=](const EnvironmentOptions& o) { return std::string(o.*field == first_value ? first : second); }};
}

const std::vector<OptionKey>& option_keys() {
  using O = EnvironmentOptions;
  static const std::vector<OptionKey> keys = {
      choice_key("dv_frame", &O::dv_frame, "rtn", O::DvFrame::kRtn, "inertial", O::DvFrame::kInertial),
      {"pc_method", [](O& o, std::string_view v) { o.pc.method = pc_method_by_name(v); },
       [](const O& o) { return std::string(to_string(o.pc.method)); }},
      {"sigma_protected_m",
       [](O& o, std::string_view v) { o.pc.sigma_protected_ntw_m = parse_vec3(v, "sigma_protected_m"); },
       [](const O& o) { return vec3_text(o.pc.sigma_protected_ntw_m); }},
      {"sigma_debris_m",
       [](O& o, std::string_view v) { o.pc.sigma_debris_ntw_m = parse_vec3(v, "sigma_debris_m"); },
       [](const O& o) { return vec3_text(o.pc.sigma_debris_ntw_m); }},
      {"noise", [](O& o, std::string_view v) { o.noise = parse_bool(v, "noise"); },
       [](const O& o) { return std::string(o.noise ? "on" : "off"); }},
      vec3_key("bias_position_sigma_m", &O::bias_position_sigma_m),
      vec3_key("bias_velocity_sigma_mps", &O::bias_velocity_sigma_mps),
      vec3_key("noise_position_sigma_m", &O::noise_position_sigma_m),
      vec3_key("noise_velocity_sigma_mps", &O::noise_velocity_sigma_mps),
      number_key("f_min", &O::f_min),
      number_key("own_position_sigma_m", &O::own_position_sigma_m),
      number_key("own_velocity_sigma_mps", &O::own_velocity_sigma_mps),
      number_key("base_step_s", &O::base_step_s),
      number_key("screening_distance_m", &O::screening_distance_m),
      number_key("end_margin_s", &O::end_margin_s),
      choice_key("obs", &O::features, "relative", O::FeatureSet::kRelative, "raw", O::FeatureSet::kRaw),
      {"feature_slots",
       [](O& o, std::string_view v) {
         o.feature_slots = static_cast<int>(parse_integer(v, "feature_slots"));
       },
       [](const O& o) { return std::to_string(o.feature_slots); }},
      number_key("deviation_clip", &O::deviation_clip),
      threshold_key("threshold_pc", RewardComponent::kPc),
      threshold_key("threshold_dv_mps", RewardComponent::kFuel),
      threshold_key("threshold_da_m", RewardComponent::kA),
      threshold_key("threshold_de", RewardComponent::kE),
      threshold_key("threshold_di_rad", RewardComponent::kI),
      threshold_key("threshold_draan_rad", RewardComponent::kRaan),
      threshold_key("threshold_dargp_rad", RewardComponent::kArgp),
      number_key("burn_cost", &O::burn_cost),
      {"max_decisions",
       [](O& o, std::string_view v) {
         const long long n = parse_integer(v, "max_decisions");
         if (n < 0 || n > 1000000)
           throw std::invalid_argument("max_decisions: expected 0..1000000, got " + quoted_value(v));
         o.max_decisions = static_cast<int>(n);
       },
       [](const O& o) { return std::to_string(o.max_decisions); }},
      {"first_decision_lead_s",
       [](O& o, std::string_view v) {
         if (v == "start")
           o.first_decision_lead_s.reset();
         else
           o.first_decision_lead_s = parse_finite_double(v, "first_decision_lead_s");
       },
       [](const O& o) {
         return o.first_decision_lead_s ? format_double(*o.first_decision_lead_s) : std::string("start");
       }},
      number_key("rtol", &O::rtol),
      number_key("prediction_rtol", &O::prediction_rtol),
      choice_key("two_body", &O::two_body, "closed-form", PropagatorOptions::Method::kAutomatic, "cvode",
                 PropagatorOptions::Method::kNumerical),
      choice_key("features", &O::feature_prediction, "exact", O::FeaturePrediction::kExact, "fast",
                 O::FeaturePrediction::kFast),
  };
  return keys;
}

}  // namespace

EnvironmentOptions EnvironmentOptions::preset_by_name(std::string_view name) {
  EnvironmentOptions o;
  o.preset = std::string(name);
  if (name == "paper") return o;
  if (name == "space-navigator") {
    o.dv_frame = DvFrame::kInertial;
    o.pc.method = PcMethod::kChenBai;
    o.noise = false;
    return o;
  }
  throw std::invalid_argument("unknown preset " + quoted_value(name) +
                              " (valid: " + join_names(preset_names()) + ")");
}

std::vector<std::string> EnvironmentOptions::preset_names() { return {"paper", "space-navigator"}; }

std::vector<std::string> EnvironmentOptions::keys() {
  std::vector<std::string> names;
  for (const OptionKey& k : option_keys()) names.emplace_back(k.name);
  return names;
}

void EnvironmentOptions::set(std::string_view key, std::string_view value) {
  for (const OptionKey& k : option_keys()) {
    if (key == k.name) {
      k.set(*this, value);
      return;
    }
  }
  throw std::invalid_argument("unknown environment key " + quoted_value(key) +
                              " (valid: " + join_names(keys()) + ")");
}

std::vector<std::pair<std::string, std::string>> EnvironmentOptions::key_values() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const OptionKey& k : option_keys()) out.emplace_back(k.name, k.get(*this));
  return out;
}

bool EnvironmentOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!pc.IsValid(error)) return false;
  const auto non_negative = [](const Vec3& v) { return v.allFinite() && v.minCoeff() >= 0.0; };
  if (!non_negative(bias_position_sigma_m) || !non_negative(bias_velocity_sigma_mps) ||
      !non_negative(noise_position_sigma_m) || !non_negative(noise_velocity_sigma_mps))
    return fail("observation sigmas must not be negative");
  if (!(f_min >= 0.0 && f_min <= 1.0)) return fail("f_min must be in [0, 1]");
  if (!(own_position_sigma_m >= 0.0) || !(own_velocity_sigma_mps >= 0.0))
    return fail("own_position_sigma_m and own_velocity_sigma_mps must not be negative");
  // Ranges that keep an episode finite: a base step of at least 1 s, a margin of at most
  // ten days past the window, a screening sphere within the Moon's distance.
  if (!(base_step_s >= 1.0 && base_step_s <= 86400.0)) return fail("base_step_s must be in [1, 86400] s");
  if (!(screening_distance_m > 0.0 && screening_distance_m <= 4e8))
    return fail("screening_distance_m must be in (0, 4e8] m");
  if (!(end_margin_s >= 0.0 && end_margin_s <= 864000.0))
    return fail("end_margin_s must be in [0, 864000] s");
  if (feature_slots < 1 || feature_slots > 64) return fail("feature_slots must be in [1, 64]");
  if (!(deviation_clip >= 1.0 && deviation_clip <= 1e6)) return fail("deviation_clip must be in [1, 1e6]");
  if (!(burn_cost >= 0.0 && burn_cost <= 1e6)) return fail("burn_cost must be in [0, 1e6]");
  if (max_decisions < 0 || max_decisions > 1000000) return fail("max_decisions must be in [0, 1000000]");
  if (first_decision_lead_s && !(*first_decision_lead_s >= 0.0 && *first_decision_lead_s <= 1e9))
    return fail("first_decision_lead_s must be 'start' or in [0, 1e9] s");
  for (std::size_t k = 0; k < thresholds.values.size(); ++k) {
    if (!(thresholds.values[k] > 0.0) || !std::isfinite(thresholds.values[k]))
      return fail("threshold_" + std::string(component_name(static_cast<RewardComponent>(k))) +
                  " must be positive");
  }
  std::string why;
  if (!PropagatorOptions::for_rtol(rtol).IsValid(&why)) return fail("rtol: " + why);
  if (!PropagatorOptions::for_rtol(prediction_rtol).IsValid(&why)) return fail("prediction_rtol: " + why);
  return true;
}

namespace {

// A position covariance diagonal along an object's R, T, N, in inertial axes: as it is when the
// variances are equal (the same along any axes, with no rounding from a rotation).
Mat3 position_covariance_in_inertial(const Vec3& variances_rtn, const CartesianState& object) {
  if (variances_rtn[0] == variances_rtn[1] && variances_rtn[1] == variances_rtn[2])
    return variances_rtn.asDiagonal();
  return covariance_rtn_to_inertial(variances_rtn.asDiagonal(), object);
}

}  // namespace

Vec6 EnvironmentOptions::reported_debris_variances_rtn(double bias_scale) const {
  Vec6 var;
  if (pc.method == PcMethod::kChenBai) {
    var.head<3>() = pc.sigma_debris_ntw_m.cwiseAbs2();
  } else {
    var.head<3>() = (bias_scale * bias_position_sigma_m).cwiseAbs2() + noise_position_sigma_m.cwiseAbs2();
  }
  var.tail<3>() = (bias_scale * bias_velocity_sigma_mps).cwiseAbs2() + noise_velocity_sigma_mps.cwiseAbs2();
  return var;
}

Vec6 EnvironmentOptions::reported_protected_variances_rtn() const {
  Vec6 var;
  if (pc.method == PcMethod::kChenBai) {
    var.head<3>() = pc.sigma_protected_ntw_m.cwiseAbs2();
  } else {
    var.head<3>().setConstant(own_position_sigma_m * own_position_sigma_m);
  }
  var.tail<3>().setConstant(own_velocity_sigma_mps * own_velocity_sigma_mps);
  return var;
}

Mat6 EnvironmentOptions::reported_protected_covariance(const CartesianState& protected_object) const {
  const Vec6 var = reported_protected_variances_rtn();
  Mat6 cov = Mat6::Zero();
  cov.topLeftCorner<3, 3>() = position_covariance_in_inertial(var.head<3>(), protected_object);
  cov.bottomRightCorner<3, 3>() = var.tail<3>().asDiagonal();  // always the same along any axes
  return cov;
}

EnvironmentOptions::TcaCovariances EnvironmentOptions::covariances_at_tca(
    const CartesianState& protected_at_tca, const CartesianState& debris_at_tca) const {
  const Mat3 to_inertial = rtn_basis(debris_at_tca.position_m, debris_at_tca.velocity_mps);
  // Made as a new matrix, not assigned to one: Eigen evaluates the two differently in the last bit,
  // and the episodes' Pc keeps its bits.
  const Mat3 debris_m2 =
      to_inertial * reported_debris_variances_rtn(f_min).head<3>().asDiagonal() * to_inertial.transpose();
  return {position_covariance_in_inertial(reported_protected_variances_rtn().head<3>(), protected_at_tca),
          debris_m2};
}

}  // namespace cambench

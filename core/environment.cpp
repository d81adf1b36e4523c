#include "cambench/core/environment.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "cambench/core/constants.h"
#include "cambench/core/format.h"
#include "cambench/core/frames.h"
#include "cambench/core/random.h"
#include "cambench/core/seed_purposes.h"
#include "cambench/core/spec_string.h"

namespace cambench {

namespace {

Action make_action(double dv_r, double dv_t, double dv_n, double wait_days) {
  Action a;
  a.dv_mps = Vec3(dv_r, dv_t, dv_n);
  a.wait_s = wait_days * 86400.0;
  return a;
}

Mat6 block_rotation(const Mat3& m) {
  Mat6 r = Mat6::Zero();
  r.topLeftCorner<3, 3>() = m;
  r.bottomRightCorner<3, 3>() = m;
  return r;
}

// ---- option parsing -------------------------------------------------------------------------------

bool parse_bool(std::string_view text, std::string_view key) {
  if (text == "1" || text == "true" || text == "on") return true;
  if (text == "0" || text == "false" || text == "off") return false;
  throw std::invalid_argument(std::string(key) + ": expected on/off, true/false or 1/0, got '" +
                              std::string(text) + "'");
}

// One number for all three axes or three comma-separated numbers.
Vec3 parse_vec3(std::string_view text, std::string_view key) {
  const auto parts = split(text, ',');
  if (parts.size() == 1) {
    const double v = parse_finite_double(parts[0], key);
    return Vec3(v, v, v);
  }
  if (parts.size() != 3)
    throw std::invalid_argument(std::string(key) + ": expected one number or three (R,T,N), got '" +
                                std::string(text) + "'");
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

const std::vector<OptionKey>& option_keys() {
  using O = EnvironmentOptions;
  static const std::vector<OptionKey> keys = {
      {"dv_frame",
       [](O& o, std::string_view v) {
         if (v == "rtn")
           o.dv_frame = O::DvFrame::kRtn;
         else if (v == "inertial")
           o.dv_frame = O::DvFrame::kInertial;
         else
           throw std::invalid_argument("dv_frame: expected rtn or inertial, got '" + std::string(v) + "'");
       },
       [](const O& o) { return std::string(o.dv_frame == O::DvFrame::kRtn ? "rtn" : "inertial"); }},
      {"pc_method", [](O& o, std::string_view v) { o.pc.method = std::string(v); },
       [](const O& o) { return o.pc.method; }},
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
      {"obs",
       [](O& o, std::string_view v) {
         if (v == "relative")
           o.features = O::FeatureSet::kRelative;
         else if (v == "raw")
           o.features = O::FeatureSet::kRaw;
         else
           throw std::invalid_argument("obs: expected relative or raw, got '" + std::string(v) + "'");
       },
       [](const O& o) { return std::string(o.features == O::FeatureSet::kRelative ? "relative" : "raw"); }},
      {"feature_slots",
       [](O& o, std::string_view v) {
         o.feature_slots = static_cast<int>(parse_integer(v, "feature_slots"));
       },
       [](const O& o) { return std::to_string(o.feature_slots); }},
      threshold_key("threshold_pc", RewardComponent::kPc),
      threshold_key("threshold_dv_mps", RewardComponent::kFuel),
      threshold_key("threshold_da_m", RewardComponent::kA),
      threshold_key("threshold_de", RewardComponent::kE),
      threshold_key("threshold_di_rad", RewardComponent::kI),
      threshold_key("threshold_draan_rad", RewardComponent::kRaan),
      threshold_key("threshold_dargp_rad", RewardComponent::kArgp),
      number_key("rtol", &O::rtol),
      number_key("prediction_rtol", &O::prediction_rtol),
  };
  return keys;
}

}  // namespace

Action discrete_action(int index) {
  if (index < 0 || index >= kDiscreteActionCount)
    throw std::out_of_range("discrete action " + std::to_string(index) + " is not in [0, 625)");
  const auto v = [](int i) { return kDiscreteActionValues[static_cast<std::size_t>(i)]; };
  return make_action(v(index / 125), v(index / 25 % 5), v(index / 5 % 5), v(index % 5));
}

// ---- options --------------------------------------------------------------------------------------

EnvironmentOptions EnvironmentOptions::preset_by_name(std::string_view name) {
  EnvironmentOptions o;
  o.preset = std::string(name);
  if (name == "paper") return o;
  if (name == "space-navigator") {
    o.dv_frame = DvFrame::kInertial;
    o.pc.method = "chen-bai";
    o.noise = false;
    return o;
  }
  throw std::invalid_argument("unknown preset '" + std::string(name) +
                              "' (valid: " + join_names(preset_names()) + ")");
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
  throw std::invalid_argument("unknown environment key '" + std::string(key) +
                              "' (valid: " + join_names(keys()) + ")");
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
  if (!(base_step_s > 0.0)) return fail("base_step_s must be positive");
  if (!(screening_distance_m > 0.0)) return fail("screening_distance_m must be positive");
  if (!(end_margin_s >= 0.0)) return fail("end_margin_s must not be negative");
  if (feature_slots < 1 || feature_slots > 64) return fail("feature_slots must be in [1, 64]");
  for (std::size_t k = 0; k < thresholds.values.size(); ++k) {
    if (!(thresholds.values[k] > 0.0))
      return fail("threshold_" + std::string(component_name(static_cast<RewardComponent>(k))) +
                  " must be positive");
  }
  std::string why;
  if (!PropagatorOptions::for_rtol(rtol).IsValid(&why)) return fail("rtol: " + why);
  if (!PropagatorOptions::for_rtol(prediction_rtol).IsValid(&why)) return fail("prediction_rtol: " + why);
  return true;
}

ForceModel scenario_force_model(const Scenario& scenario) {
  Constants constants = constants_by_name(scenario.constants);
  constants.mu_m3ps2 = scenario.mu_m3ps2;
  return ForceModel::parse(scenario.force_model, constants);
}

// ---- the environment ------------------------------------------------------------------------------

struct Environment::Impl {
  EnvironmentOptions options;
  Scenario scenario;
  std::unique_ptr<ConjunctionPredictor> predictor;
  std::unique_ptr<Propagator> truth;
  std::unique_ptr<Propagator> reference;  // the protected object without burns, from the first burn on
  std::uint64_t seed = 0;
  std::vector<double> nominal_tca_s;  // per debris
  std::vector<Vec6> bias;             // per debris, RTN: position then velocity
  std::vector<double> hbr_m;          // per debris
  Observation observation;
  EpisodeOutcome outcome;
  RewardValues values{};
  ShapedReward shaped;
  double end_s = 0.0;
  double fuel_left_mps = 0.0;
  bool done = true;
  bool started = false;

  PropagatorOptions propagator_options(double rtol) const {
    PropagatorOptions p = PropagatorOptions::for_rtol(rtol);
    p.detect_surface_impact = scenario.surface_impacts;
    return p;
  }

  // The debris' bias scale: 1 at the start, shrinking linearly to f_min at its nominal TCA.
  double bias_scale(int debris, double t_s) const {
    const double tca = nominal_tca_s[static_cast<std::size_t>(debris)];
    if (!(tca > 0.0)) return options.f_min;
    return std::max(options.f_min, (tca - t_s) / tca);
  }

  // The debris covariance the observer reports (RTN diagonal), for bias scale f.
  Vec6 debris_variances_rtn(double f) const {
    Vec6 var;
    if (options.pc.method == "chen-bai") {
      var.head<3>() = options.pc.sigma_debris_ntw_m.cwiseAbs2();
    } else {
      var.head<3>() =
          (f * options.bias_position_sigma_m).cwiseAbs2() + options.noise_position_sigma_m.cwiseAbs2();
    }
    var.tail<3>() =
        (f * options.bias_velocity_sigma_mps).cwiseAbs2() + options.noise_velocity_sigma_mps.cwiseAbs2();
    return var;
  }

  Mat6 protected_covariance() const {
    Vec6 var;
    if (options.pc.method == "chen-bai") {
      var.head<3>() = options.pc.sigma_protected_ntw_m.cwiseAbs2();
    } else {
      var.head<3>().setConstant(options.own_position_sigma_m * options.own_position_sigma_m);
    }
    var.tail<3>().setConstant(options.own_velocity_sigma_mps * options.own_velocity_sigma_mps);
    return var.asDiagonal();  // isotropic: the same in any axes
  }

  void find_nominal_tcas() {
    const int n_debris = static_cast<int>(scenario.objects.size()) - 1;
    nominal_tca_s.assign(static_cast<std::size_t>(n_debris), std::numeric_limits<double>::quiet_NaN());
    bool all_known = true;
    for (int k = 0; k < n_debris; ++k) {
      const auto& hint = scenario.objects[static_cast<std::size_t>(k) + 1].nominal_tca_s;
      if (hint)
        nominal_tca_s[static_cast<std::size_t>(k)] = *hint;
      else
        all_known = false;
    }
    if (all_known) return;
    // A bank without hints: the closest of each debris' approaches over the window, found once.
    std::vector<CartesianState> states;
    for (const ScenarioObject& o : scenario.objects) states.push_back(o.state);
    Propagator look_ahead(scenario_force_model(scenario), 0.0, states,
                          propagator_options(options.prediction_rtol));
    look_ahead.watch_closest_approaches(0);
    std::vector<double> best(static_cast<std::size_t>(n_debris), std::numeric_limits<double>::infinity());
    for (const ClosestApproach& ca : look_ahead.propagate_to(end_s + options.end_margin_s)) {
      const auto k = static_cast<std::size_t>(ca.object - 1);
      if (scenario.objects[k + 1].nominal_tca_s || ca.miss_m >= best[k]) continue;
      best[k] = ca.miss_m;
      nominal_tca_s[k] = ca.tca_s;
    }
    for (double& t : nominal_tca_s) {
      if (std::isnan(t)) t = end_s;
    }
  }

  void observe(int decision) {
    Observation& obs = observation;
    obs.time_s = truth->time_s();
    obs.end_s = end_s;
    obs.decision = decision;
    obs.fuel_left_mps = fuel_left_mps;
    obs.fuel_budget_mps = scenario.objects[0].fuel_mps;
    obs.known_values = values;
    obs.known_values[static_cast<std::size_t>(RewardComponent::kPc)] = 0.0;
    obs.hbr_m = hbr_m;
    obs.predictions.clear();
    obs.features.clear();
    obs.truth.reset();
    const auto& states = truth->states();
    Random noise(derive_seed(seed, static_cast<std::uint64_t>(decision), seed_purpose::kObservationNoise));
    const auto draw = [&](double sigma) { return options.noise ? sigma * noise.normal() : 0.0; };

    obs.protected_object.radius_m = scenario.objects[0].radius_m;
    obs.protected_object.covariance = protected_covariance();
    obs.protected_object.state = states[0];
    for (int axis = 0; axis < 3; ++axis) {
      obs.protected_object.state.position_m[axis] += draw(options.own_position_sigma_m);
      obs.protected_object.state.velocity_mps[axis] += draw(options.own_velocity_sigma_mps);
    }

    obs.debris.resize(states.size() - 1);
    for (std::size_t k = 0; k + 1 < states.size(); ++k) {
      const CartesianState& x = states[k + 1];
      const Mat6 to_inertial = block_rotation(rtn_basis(x.position_m, x.velocity_mps));
      const double f = bias_scale(static_cast<int>(k), obs.time_s);
      Vec6 error_rtn = Vec6::Zero();
      if (options.noise) {
        Vec6 sigma;
        sigma << options.noise_position_sigma_m, options.noise_velocity_sigma_mps;
        for (int i = 0; i < 6; ++i) error_rtn[i] = f * bias[k][i] + draw(sigma[i]);
      }
      ObservedObject& o = obs.debris[k];
      o.radius_m = scenario.objects[k + 1].radius_m;
      o.state = CartesianState::from_vector(x.as_vector() + to_inertial * error_rtn);
      o.covariance = to_inertial * debris_variances_rtn(f).asDiagonal() * to_inertial.transpose();
    }
  }

  // Scores the truth's closest approaches and keeps the running total.
  void score(const std::vector<ClosestApproach>& approaches) {
    for (const ClosestApproach& ca : approaches) {
      const auto k = static_cast<std::size_t>(ca.object - 1);
      if (std::isnan(outcome.min_miss_m) || ca.miss_m < outcome.min_miss_m) outcome.min_miss_m = ca.miss_m;
      if (ca.miss_m < hbr_m[k]) outcome.collision = true;
      // At TCA the reported covariance is f_min^2 S_epi + S_ale.
      const Mat3 to_inertial = rtn_basis(ca.secondary.position_m, ca.secondary.velocity_mps);
      const Mat3 cov_debris =
          to_inertial * debris_variances_rtn(options.f_min).head<3>().asDiagonal() * to_inertial.transpose();
      const Mat3 cov_protected = protected_covariance().topLeftCorner<3, 3>();
      ScoredConjunction scored{
          static_cast<int>(k),        ca.tca_s, ca.miss_m, 0.0, PcStatus::kOk, ca.primary, ca.secondary,
          cov_protected + cov_debris, hbr_m[k]};
      if (ca.miss_m < options.screening_distance_m) {
        const PcResult r =
            options.pc.evaluate(ca.primary, cov_protected, scenario.objects[0].radius_m, ca.secondary,
                                cov_debris, scenario.objects[k + 1].radius_m, hbr_m[k]);
        if (!std::isfinite(r.pc))
          throw std::runtime_error("Pc of the conjunction with debris " + std::to_string(k) +
                                   " at t = " + format_double(ca.tca_s) + " s: " + r.message);
        scored.pc = r.pc;
        scored.status = r.status;
        outcome.conjunctions.push_back(scored);
      }
      outcome.closest_approaches.push_back(std::move(scored));
    }
    std::vector<double> p;
    for (const ScoredConjunction& c : outcome.conjunctions) p.push_back(c.pc);
    values[static_cast<std::size_t>(RewardComponent::kPc)] = combine_probabilities(p);
  }

  // Deviations of the protected orbit from its unmaneuvered reference at the truth's epoch.
  void update_deviations(Propagator::Landing landing) {
    if (!reference) return;  // never burned: no deviation
    reference->propagate_to(truth->time_s(), landing);
    set_element_deviations(state_to_elements(truth->state(0), scenario.mu_m3ps2),
                           state_to_elements(reference->state(0), scenario.mu_m3ps2), &values);
  }
};

Environment::Environment(EnvironmentOptions options) : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("environment: " + why);
  impl_->options = std::move(options);
  impl_->shaped = ShapedReward(impl_->options.thresholds);
}

Environment::~Environment() = default;
Environment::Environment(Environment&&) noexcept = default;
Environment& Environment::operator=(Environment&&) noexcept = default;

void Environment::reset(const Scenario& scenario, std::uint64_t episode_seed) {
  Impl& s = *impl_;
  if (scenario.objects.empty()) throw std::invalid_argument("scenario '" + scenario.id + "' has no objects");
  if (!(scenario.duration_s > 0.0))
    throw std::invalid_argument("scenario '" + scenario.id + "' has no window");
  s.scenario = scenario;
  s.seed = episode_seed;
  s.end_s = scenario.duration_s;
  s.fuel_left_mps = scenario.objects[0].fuel_mps;
  s.values = {};
  s.shaped = ShapedReward(s.options.thresholds);
  s.outcome = {};
  s.outcome.min_miss_m = std::numeric_limits<double>::quiet_NaN();
  s.reference.reset();
  const ForceModel model = scenario_force_model(scenario);
  s.predictor = std::make_unique<ConjunctionPredictor>(model, s.propagator_options(s.options.prediction_rtol),
                                                       s.options.pc, s.end_s, s.options.end_margin_s,
                                                       s.options.screening_distance_m);
  const std::size_t n_debris = scenario.objects.size() - 1;
  s.hbr_m.resize(n_debris);
  for (std::size_t k = 0; k < n_debris; ++k) {
    s.hbr_m[k] =
        scenario.hbr_m ? *scenario.hbr_m : scenario.objects[0].radius_m + scenario.objects[k + 1].radius_m;
  }
  s.find_nominal_tcas();
  // The epistemic bias of each debris, drawn first and in debris order.
  Random bias(derive_seed(episode_seed, 0, seed_purpose::kObservationBias));
  Vec6 sigma;
  sigma << s.options.bias_position_sigma_m, s.options.bias_velocity_sigma_mps;
  s.bias.assign(n_debris, Vec6::Zero());
  for (Vec6& b : s.bias) {
    for (int i = 0; i < 6; ++i) b[i] = sigma[i] * bias.normal();
  }
  std::vector<CartesianState> states;
  for (const ScenarioObject& o : scenario.objects) states.push_back(o.state);
  s.truth = std::make_unique<Propagator>(model, 0.0, std::move(states), s.propagator_options(s.options.rtol));
  s.truth->watch_closest_approaches(0);
  s.done = false;
  s.started = true;
  s.observe(0);
}

const Observation& Environment::observation() const { return impl_->observation; }
bool Environment::done() const { return impl_->done; }

StepResult Environment::step(const Action& action) {
  Impl& s = *impl_;
  if (s.done) throw std::logic_error("step() after the episode ended (call reset)");
  if (!action.dv_mps.allFinite() || !std::isfinite(action.wait_s))
    throw std::invalid_argument("action is not finite");
  StepResult result;
  const double t = s.truth->time_s();
  const double dv = action.dv_mps.norm();
  if (dv > 0.0) {
    // A tiny tolerance so that spending exactly the budget in several burns is not refused by rounding.
    if (dv > s.fuel_left_mps + 1e-12) {
      result.infeasible = true;
      ++s.outcome.infeasible_actions;
    } else {
      const CartesianState& p = s.truth->state(0);
      if (!s.reference) {
        s.reference = std::make_unique<Propagator>(s.truth->force_model(), t, std::vector<CartesianState>{p},
                                                   s.propagator_options(s.options.rtol));
      }
      const Vec3 dv_inertial = s.options.dv_frame == EnvironmentOptions::DvFrame::kRtn
                                   ? rtn_to_inertial(action.dv_mps, p)
                                   : action.dv_mps;
      s.truth->apply_burn(0, dv_inertial);
      s.fuel_left_mps = std::max(0.0, s.fuel_left_mps - dv);
      s.values[static_cast<std::size_t>(RewardComponent::kFuel)] += dv;
      ++s.outcome.n_burns;
      result.burned = true;
    }
  }
  const double next =
      action.wait_s < 0.0 ? s.end_s : t + (action.wait_s == 0.0 ? s.options.base_step_s : action.wait_s);
  ++s.outcome.n_decisions;
  // Waits that add up to the window (10 x 86.4 s) may miss its end by rounding: that is the end.
  if (next < s.end_s - 1e-9 * s.end_s) {
    s.score(s.truth->propagate_to(next, Propagator::Landing::kInterpolated));
    s.update_deviations(Propagator::Landing::kInterpolated);
  } else {
    s.score(s.truth->propagate_to(s.end_s, Propagator::Landing::kExact));
    s.update_deviations(Propagator::Landing::kExact);
    // Encounters just past the window's end still count (SPEC §5); the deviations are the window's.
    if (s.options.end_margin_s > 0.0)
      s.score(s.truth->propagate_to(s.end_s + s.options.end_margin_s, Propagator::Landing::kInterpolated));
    s.done = true;
  }
  result.reward = s.shaped.step(s.values);
  s.outcome.shaped_return += result.reward;
  result.done = s.done;
  if (s.done) {
    s.outcome.values = s.values;
    s.outcome.pc_total = s.values[static_cast<std::size_t>(RewardComponent::kPc)];
    s.outcome.dv_mps = s.values[static_cast<std::size_t>(RewardComponent::kFuel)];
    s.outcome.reward = evaluate_reward(s.values, s.options.thresholds);
  } else {
    s.observe(s.outcome.n_decisions);
  }
  return result;
}

const EpisodeOutcome& Environment::outcome() const {
  if (!impl_->started || !impl_->done) throw std::logic_error("the episode has not ended");
  return impl_->outcome;
}

std::vector<CartesianState> Environment::truth() const {
  if (!impl_->truth) throw std::logic_error("no episode (call reset)");
  return impl_->truth->states();
}

const EnvironmentOptions& Environment::options() const { return impl_->options; }
const ConjunctionPredictor& Environment::predictor() const {
  if (!impl_->predictor) throw std::logic_error("no episode (call reset)");
  return *impl_->predictor;
}
const Scenario& Environment::scenario() const { return impl_->scenario; }

std::vector<PredictedConjunction> Environment::predict(const Observation& obs) const {
  return predictor().predict(obs.time_s, obs.protected_object, obs.debris, obs.hbr_m);
}

int Environment::feature_count() const {
  const int k = impl_->options.feature_slots;
  return impl_->options.features == EnvironmentOptions::FeatureSet::kRelative ? 7 + 12 * k : 6 * (1 + k);
}

std::vector<double> Environment::features(const Observation& obs) const {
  const EnvironmentOptions& o = impl_->options;
  const auto slots = static_cast<std::size_t>(o.feature_slots);
  const auto clip = [](double v, double limit) { return std::clamp(v, -limit, limit); };
  std::vector<double> f;
  f.reserve(static_cast<std::size_t>(feature_count()));
  if (o.features == EnvironmentOptions::FeatureSet::kRaw) {
    // The paper's literal observation: positions over 10,000 km, velocities over 10 km/s.
    const auto push_state = [&](const CartesianState& x) {
      for (int i = 0; i < 3; ++i) f.push_back(x.position_m[i] / 1e7);
      for (int i = 0; i < 3; ++i) f.push_back(x.velocity_mps[i] / 1e4);
    };
    push_state(obs.protected_object.state);
    for (std::size_t k = 0; k < slots; ++k) {
      if (k < obs.debris.size())
        push_state(obs.debris[k].state);
      else
        f.insert(f.end(), 6, 0.0);
    }
    return f;
  }
  f.push_back(obs.fuel_budget_mps > 0.0 ? obs.fuel_left_mps / obs.fuel_budget_mps : 0.0);
  f.push_back(obs.time_s / obs.end_s);
  for (int c = static_cast<int>(RewardComponent::kA); c <= static_cast<int>(RewardComponent::kArgp); ++c) {
    f.push_back(
        clip(obs.known_values[static_cast<std::size_t>(c)] / o.thresholds.values[static_cast<std::size_t>(c)],
             10.0));
  }
  std::vector<PredictedConjunction> ahead =
      obs.predictions.size() == obs.debris.size() && !obs.debris.empty() ? obs.predictions : predict(obs);
  // Most dangerous first: higher Pc, then smaller miss, then debris order.
  std::stable_sort(ahead.begin(), ahead.end(),
                   [](const PredictedConjunction& a, const PredictedConjunction& b) {
                     if (a.found != b.found) return a.found;
                     if (a.pc != b.pc) return a.pc > b.pc;
                     return a.miss_m < b.miss_m;
                   });
  for (std::size_t k = 0; k < slots; ++k) {
    if (k >= ahead.size() || !ahead[k].found) {
      f.insert(f.end(), 12, 0.0);
      continue;
    }
    const PredictedConjunction& p = ahead[k];
    const ObservedObject& d = obs.debris[static_cast<std::size_t>(p.debris)];
    f.push_back(1.0);
    f.push_back(clip((p.tca_s - obs.time_s) / obs.end_s, 1.0));
    for (int i = 0; i < 3; ++i) f.push_back(clip(p.miss_rtn_m[i] / 1e3, 10.0));
    for (int i = 0; i < 3; ++i) f.push_back(p.relative_velocity_rtn_mps[i] / 1e4);
    f.push_back(std::log10(std::max(p.pc, 1e-30)) / 10.0);
    const Mat3 rtn = rtn_basis(d.state.position_m, d.state.velocity_mps);
    const Mat3 cov_rtn = rtn.transpose() * d.covariance.topLeftCorner<3, 3>() * rtn;
    for (int i = 0; i < 3; ++i) f.push_back(std::sqrt(std::max(cov_rtn(i, i), 0.0)) / 1e3);
  }
  return f;
}

}  // namespace cambench
